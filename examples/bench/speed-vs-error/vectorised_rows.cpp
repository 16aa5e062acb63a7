// The model and DEM rows, compiled with the machine's vector units (see vectorised_rows.hpp).
#include "vectorised_rows.hpp"

#include "dem_rows.hpp"
#include "model_rows.hpp"

namespace speed_vs_error {

void run_model_rows(std::vector<Row>& rows, int states, int repeats) {
  model_rows(rows, states, repeats);
}

void run_dem_rows(std::vector<Row>& rows, const DemRowSettings& settings, int repeats) {
  dem_rows(rows, settings, repeats);
}

}  // namespace speed_vs_error
