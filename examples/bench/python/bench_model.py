"""gapstiff from Python: shear_modulus on 10^6 float64 states against the same call in C++ and
against numpy's formula written out, side by side in one run, and the cost of a call on one
state.

    cmake --build build/release --target python-benchmark
    # or: PYTHONPATH=build/release/python /usr/bin/python3 examples/bench/python/bench_model.py \
    #         --cpp build/release/bin/gapstiff-bench-python-cpp

Targets: within 1.5x of C++, at least 4x faster than numpy's formula, a call on one state under
1 us more than the C++ call. Prints the machine's load, the numpy build (its SIMD and BLAS
configuration, nothing unset) and every figure; times are medians of repeated calls after a
warm-up.
"""

import argparse
import contextlib
import io
import json
import os
import platform
import statistics
import subprocess
import sys
import time
import timeit

import numpy as np

import gapstiff as gs


def median_seconds(call, repeats):
    call()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def numpy_formula(p, e, sigma3, psi_a, rho_f, rho_a):
    """Eqs. (2), (3), (10)-(12), (16), (17) written out with numpy."""
    r = psi_a * rho_f / ((1 - psi_a) * rho_a)
    e_m = (1 + r) * e
    phi_a = r / ((1 + r) * (1 + e))
    G_m = p.A * p.sigma_r * e_m ** -p.alpha * (sigma3 / p.sigma_r) ** p.n
    return (p.phi_tilde / (p.phi_tilde - phi_a)) ** p.eta * G_m


def machine():
    load = os.getloadavg()
    cpu = "unknown CPU"
    with contextlib.suppress(OSError):
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    return (f"{platform.node()}: {cpu}, {os.cpu_count()} cores, load average "
            f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")


def numpy_build():
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        np.show_config()
    lines = [f"numpy {np.__version__} ({np.__file__})"]
    keep = ("blas_opt_info", "lapack_opt_info", "baseline", "found", "libraries")
    section = ""
    for line in text.getvalue().splitlines():
        if line and not line.startswith(" "):
            section = line.strip().rstrip(":")
        if section in ("blas_opt_info", "lapack_opt_info") and "libraries" in line:
            lines.append(f"  {section}: {line.strip()}")
        elif any(line.strip().startswith(k) for k in keep[2:4]):
            lines.append(f"  SIMD {line.strip()}")
    try:
        import threadpoolctl
        for pool in threadpoolctl.threadpool_info():
            lines.append(f"  threadpool: {pool.get('internal_api')} {pool.get('version')} "
                         f"{pool.get('num_threads')} threads")
    except ImportError:
        lines.append("  threadpoolctl not installed (numpy's elementwise formula uses no BLAS)")
    lines.append("  OMP_NUM_THREADS=" + os.environ.get("OMP_NUM_THREADS", "(unset)") +
                 ", OPENBLAS_NUM_THREADS=" + os.environ.get("OPENBLAS_NUM_THREADS", "(unset)"))
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpp", required=True, help="the gapstiff-bench-python-cpp program")
    parser.add_argument("--states", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--calibration-cpp", help="the gapstiff-bench-python-calibration program")
    parser.add_argument("--calibration-data", help="the CSV file of the calibration benchmark")
    parser.add_argument("--fit-repeats", type=int, default=51)
    args = parser.parse_args()
    n, repeats = args.states, args.repeats

    print("gapstiff Python benchmark:", time.strftime("%Y-%m-%d %H:%M:%S %Z"))
    print(machine())
    print(f"Python {platform.python_version()} ({sys.executable}), gapstiff {gs.__version__} "
          f"({gs.__file__})")
    print(numpy_build())

    t = np.arange(n) / n                       # the states of shear_modulus_cpp
    e = 0.45 + 0.3 * t
    sigma3 = 50e3 + 150e3 * (1 - t)
    psi_a = 0.289
    preset = gs.presets["dem-spherical"]
    p = preset.parameters

    done = subprocess.run([args.cpp, str(n), str(repeats)], capture_output=True, text=True,
                          check=True)
    cpp = json.loads(done.stdout)
    py = median_seconds(lambda: gs.shear_modulus(e, sigma3, psi_a, preset=preset), repeats)
    out = np.empty(n)
    py_out = median_seconds(lambda: gs.shear_modulus(e, sigma3, psi_a, preset=preset, out=out),
                            repeats)
    npy = median_seconds(lambda: numpy_formula(p, e, sigma3, psi_a, preset.rho_f, preset.rho_a),
                         repeats)
    G = gs.shear_modulus(e, sigma3, psi_a, preset=preset)
    difference = np.max(np.abs(G / numpy_formula(p, e, sigma3, psi_a, preset.rho_f,
                                                  preset.rho_a) - 1))
    same_states = abs(float(np.sum(G)) - cpp["sum_G"]) < 1e-12 * cpp["sum_G"]

    calls = 200_000
    scalar = {}
    for label, stmt in [
        ("gs.shear_modulus(0.517, 100e3, 0.289)", "f(0.517, 100e3, 0.289)"),
        ("gs.shear_modulus(0.517, 100e3, psi_a=0.289, preset='dem-spherical')",
         "f(0.517, 100e3, psi_a=0.289, preset='dem-spherical')"),
    ]:
        scalar[label] = min(timeit.repeat(stmt, globals={"f": gs.shear_modulus}, number=calls,
                                          repeat=7)) / calls * 1e9
    baseline = min(timeit.repeat("f(0.5, 1.0)", setup="import math; f = math.hypot",
                                 number=calls, repeat=7)) / calls * 1e9

    print(f"\nshear_modulus on {n:,} float64 states (dem-spherical, psi_a = {psi_a}), median of "
          f"{repeats} calls:")
    rows = [
        ("C++ gapstiff::shear_modulus (State<ArrayXd> -> ArrayXd)", cpp["seconds_per_call"]),
        ("Python gapstiff.shear_modulus(e, sigma3, psi_a)", py),
        ("Python gapstiff.shear_modulus(..., out=out)", py_out),
        ("numpy formula written out", npy),
    ]
    for label, seconds in rows:
        print(f"  {label:58s} {seconds * 1e3:8.2f} ms  {seconds * 1e9 / n:6.2f} ns/state")
    print(f"  (the same states as C++'s: sums of G {'agree' if same_states else 'DIFFER'}; "
          f"largest relative difference from numpy's formula {difference:.1e})")
    ratio_cpp = py / cpp["seconds_per_call"]
    ratio_numpy = npy / py
    print(f"\n  Python / C++             {ratio_cpp:5.2f}   (target <= 1.5)  "
          f"{'met' if ratio_cpp <= 1.5 else 'NOT met'}")
    print(f"  numpy formula / Python   {ratio_numpy:5.2f}   (target >= 4)    "
          f"{'met' if ratio_numpy >= 4 else 'NOT met'}")
    print(f"\nOne state (best of 7 x {calls:,} calls):")
    print(f"  C++ gapstiff::shear_modulus(p, m, State<double>)           "
          f"{cpp['scalar_ns_per_call']:7.1f} ns")
    worst = 0.0
    for label, ns in scalar.items():
        overhead = ns - cpp["scalar_ns_per_call"]
        worst = max(worst, overhead)
        print(f"  {label:70s} {ns:7.1f} ns  (+{overhead:.1f} ns over C++)")
    print(f"  (a Python call of math.hypot(0.5, 1.0) for scale: {baseline:.1f} ns)")
    print(f"  overhead of the call   {worst:5.0f} ns (target < 1000 ns)  "
          f"{'met' if worst < 1000 else 'NOT met'}")
    if args.calibration_cpp and args.calibration_data:
        calibration(args.calibration_cpp, args.calibration_data, args.fit_repeats)
    print("\n" + machine())


def calibration(program, path, repeats):
    """gapstiff.calibrate on a file (read and fit, as in C++) and on its columns already in
    memory, against C++'s read_csv + calibrate of the same file."""
    done = subprocess.run([program, path, str(repeats)], capture_output=True, text=True,
                          check=True)
    cpp = json.loads(done.stdout)
    from_file = median_seconds(lambda: gs.calibrate(path), repeats)
    import csv
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    columns = {}
    for name in rows[0]:
        try:
            columns[name] = np.array([float(r[name]) for r in rows])
        except ValueError:
            columns[name] = [r[name] for r in rows]
    from_columns = median_seconds(lambda: gs.calibrate(columns), repeats)
    same = gs.calibrate(path).estimates["eta"] == cpp["eta"]
    print(f"\nTwo-stage calibration of {cpp['rows']} rows ({os.path.basename(path)}), median of "
          f"{repeats} calls:")
    for label, seconds in [("C++ calibration::read_csv + calibrate", cpp["seconds_per_call"]),
                           ("Python gapstiff.calibrate(path)", from_file),
                           ("Python gapstiff.calibrate(dict of numpy columns)", from_columns)]:
        print(f"  {label:58s} {seconds * 1e3:8.3f} ms")
    print(f"  (the same fit as C++'s: eta {'agrees' if same else 'DIFFERS'})")
    ratio = from_file / cpp["seconds_per_call"]
    print(f"\n  Python / C++ (the file)  {ratio:5.2f}   (target <= 1.5)  "
          f"{'met' if ratio <= 1.5 else 'NOT met'}")


if __name__ == "__main__":
    main()
