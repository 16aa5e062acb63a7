# Included by tests/fuzz/CMakeLists.txt: what peers hand the DEM (LAMMPS data files, checkpoints,
# series part files) and the programs' numeric options.
gapstiff_add_fuzzer(fuzz_options options gapstiff::core)
if(TARGET gapstiff::dem)
  gapstiff_add_fuzzer(fuzz_lammps lammps gapstiff::dem)
  gapstiff_add_fuzzer(fuzz_checkpoint checkpoint gapstiff::dem)
  gapstiff_add_fuzzer(fuzz_series_part series_part gapstiff::dem)
endif()
