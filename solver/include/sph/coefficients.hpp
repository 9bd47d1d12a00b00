// The analysis of a body's force-coefficient history (forces.hpp), for summary.json
// `coefficients` (reference/cylinder.md):
//   Shedding: C_L is smoothed by a centred moving average (`smoothing` wide, to take out the
//     acoustic noise of a weakly compressible run) and its up-crossings of its mean over the
//     last half of the record are found, with a hysteresis of ±30 % of its amplitude there, so
//     that the noise does not add crossings. Consecutive up-crossings bound whole periods. The
//     averaging window is the last run of whole periods whose C_L amplitude and length are both
//     within `tolerance` of the last period's (the transient of the wake's growth is left out).
//     Over the window: cd_mean, the time mean of C_D; cl_amplitude, the mean over its periods of
//     each period's half peak-to-peak of the smoothed C_L (cl_peak_amplitude: half its
//     peak-to-peak over the whole window, which the largest noisy peak sets); cl_rms, its
//     root-mean-square departure from its mean; the Strouhal number St = f L / U with
//     f = periods / window length.
//   A steady wake: when the smoothed C_L varies by less than `min_amplitude` (half
//     peak-to-peak) over the last half of the record, or over every period of the window, there
//     is no shedding; cd_final is the mean
//     C_D over the last `final_fraction` of the record (also given for a periodic one).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

namespace sph {

struct CoefficientAnalysisParams {
  double length = 1.0;     // L of St = f L / U
  double velocity = 1.0;   // U
  double smoothing = 0.0;  // width of the moving average of C_L, in time; 0: none
  double min_amplitude = 0.02;
  double tolerance = 0.1;
  double final_fraction = 0.1;
};

struct CoefficientAnalysis {
  bool periodic = false;
  int periods = 0;
  double window_start = 0.0, window_end = 0.0;
  double cd_mean = 0.0, cl_mean = 0.0, cl_amplitude = 0.0, cl_rms = 0.0, strouhal = 0.0;
  double cl_peak_amplitude = 0.0;  // half the peak-to-peak over the whole window
  double cd_final = 0.0, cl_final = 0.0;
  double final_start = 0.0;  // the start of the final window of cd_final
};

// t increasing; cd, cl of the same length.
CoefficientAnalysis analyse_coefficients(const std::vector<double>& t,
                                         const std::vector<double>& cd,
                                         const std::vector<double>& cl,
                                         const CoefficientAnalysisParams& params = {});

// A centred moving average of a signal sampled at times t, `width` wide (in time).
std::vector<double> moving_average(const std::vector<double>& t, const std::vector<double>& v,
                                   double width);

nlohmann::json to_json(const CoefficientAnalysis& a);

}  // namespace sph
