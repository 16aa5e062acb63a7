# gapstiff_vector_flags(<var>): compile flags for the machine's vector units, for targets whose
# speed is measured (benchmark libraries, the Python module): AVX-512 (F, DQ, VL, BW: Eigen 3.4's
# 8-wide double log and exp need all four; with F alone its log is slower than AVX2's) where the
# CPU has them, else AVX2 + FMA, else none (SSE2). Such a binary runs only on CPUs with those
# units, and cannot share Eigen storage with libceres (built for SSE2): Eigen's AVX builds
# allocate 32- or 64-byte-aligned storage with their own allocator, libceres frees with free().
function(gapstiff_vector_flags var)
  set(flags "")
  if(EXISTS /proc/cpuinfo)
    file(READ /proc/cpuinfo cpuinfo)
    if(cpuinfo MATCHES " avx2 " AND cpuinfo MATCHES " fma ")
      set(flags -mavx2 -mfma)
      if(cpuinfo MATCHES " avx512f " AND cpuinfo MATCHES " avx512dq " AND
         cpuinfo MATCHES " avx512vl " AND cpuinfo MATCHES " avx512bw ")
        list(APPEND flags -mavx512f -mavx512dq -mavx512vl -mavx512bw)
        if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
          # GCC 12 warns inside its own avx512fintrin.h (the deliberately undefined __Y of
          # _mm512_undefined_pd "is used uninitialized", GCC bug 105593, fixed in 13).
          list(APPEND flags -Wno-uninitialized -Wno-maybe-uninitialized)
        endif()
      endif()
    endif()
  endif()
  set(${var} "${flags}" PARENT_SCOPE)
endfunction()
