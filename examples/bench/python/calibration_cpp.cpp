// The C++ side of the Python calibration benchmark: the two-stage fit of a CSV file as
// gapstiff-calibrate makes it (calibration::read_csv, then calibration::calibrate), timed as the
// Python benchmark times gapstiff.calibrate(path): the median of `repeats` calls after one
// warm-up, each reading the file and fitting. Prints one JSON line:
//   {"rows": ..., "repeats": ..., "seconds_per_call": ..., "eta": ...}
// (eta: the fitted constant, for the Python side to check it timed the same fit)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <gapstiff/calibration/dataset.hpp>
#include <gapstiff/calibration/fit.hpp>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DATA.csv [repeats > 0]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 51;
  if (repeats <= 0) {
    std::fprintf(stderr, "usage: %s DATA.csv [repeats > 0]\n", argv[0]);
    return 2;
  }
  namespace cal = gapstiff::calibration;
  const auto fit = [&] { return cal::calibrate(cal::read_csv(path), cal::FitOptions{}); };
  const cal::FitResult first = fit();
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const cal::FitResult result = fit();
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (!result.converged) return 1;
  }
  std::nth_element(seconds.begin(), seconds.begin() + repeats / 2, seconds.end());
  std::printf("{\"rows\": %zu, \"repeats\": %d, \"seconds_per_call\": %.9g, \"eta\": %.17g}\n",
              first.rows.size(), repeats, seconds[static_cast<std::size_t>(repeats / 2)],
              first.parameters[3].value);
  return 0;
}
