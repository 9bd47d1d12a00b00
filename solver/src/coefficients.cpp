#include "sph/coefficients.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sph {
namespace {

// The trapezoidal time mean of v over the samples with t in [a, b].
double time_mean(const std::vector<double>& t, const std::vector<double>& v, double a, double b) {
  double sum = 0.0, span = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k - 1] < a || t[k] > b) continue;
    const double dt = t[k] - t[k - 1];
    sum += 0.5 * (v[k] + v[k - 1]) * dt;
    span += dt;
  }
  if (span > 0) return sum / span;
  // A single sample in the window.
  double s = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= a && t[k] <= b) {
      s += v[k];
      ++n;
    }
  }
  return n > 0 ? s / n : (v.empty() ? 0.0 : v.back());
}

}  // namespace

std::vector<double> moving_average(const std::vector<double>& t, const std::vector<double>& v,
                                   double width) {
  if (width <= 0 || v.size() < 3) return v;
  std::vector<double> out(v.size());
  const double half = 0.5 * width;
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    // The samples within half a width of t[k] (a window that shrinks at the ends).
    while (hi < v.size() && t[hi] <= t[k] + half) sum += v[hi++];
    while (t[lo] < t[k] - half) sum -= v[lo++];
    out[k] = sum / static_cast<double>(hi - lo);
  }
  return out;
}

CoefficientAnalysis analyse_coefficients(const std::vector<double>& t,
                                         const std::vector<double>& cd,
                                         const std::vector<double>& cl,
                                         const CoefficientAnalysisParams& prm) {
  if (t.size() != cd.size() || t.size() != cl.size()) {
    throw std::invalid_argument("analyse_coefficients: series of different lengths");
  }
  CoefficientAnalysis a;
  if (t.empty()) return a;
  const double t0 = t.front(), t1 = t.back();
  a.final_start = t1 - prm.final_fraction * (t1 - t0);
  a.cd_final = time_mean(t, cd, a.final_start, t1);
  a.cl_final = time_mean(t, cl, a.final_start, t1);
  a.window_start = a.final_start;
  a.window_end = t1;
  a.cd_mean = a.cd_final;
  a.cl_mean = a.cl_final;
  if (t.size() < 8) return a;

  const std::vector<double> s = moving_average(t, cl, prm.smoothing);
  const double half_start = t0 + 0.5 * (t1 - t0);
  double lo = s.back(), hi = s.back(), level = 0.0;
  int n_half = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (t[k] < half_start) continue;
    lo = std::min(lo, s[k]);
    hi = std::max(hi, s[k]);
    level += s[k];
    ++n_half;
  }
  level /= std::max(1, n_half);
  const double amplitude = 0.5 * (hi - lo);
  a.cl_amplitude = a.cl_peak_amplitude = amplitude;
  if (amplitude < prm.min_amplitude) return a;

  // Up-crossings of the mean with hysteresis.
  const double band = 0.3 * amplitude;
  std::vector<double> crossings;
  int state = 0;  // -1 below the band, +1 above it
  double last_up = -1.0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (s[k - 1] < level && s[k] >= level) {
      last_up = t[k - 1] + (level - s[k - 1]) / (s[k] - s[k - 1]) * (t[k] - t[k - 1]);
    }
    if (s[k] < level - band) {
      state = -1;
    } else if (s[k] > level + band) {
      if (state == -1 && last_up >= 0) crossings.push_back(last_up);
      state = 1;
    }
  }
  if (crossings.size() < 2) return a;

  // Periods, and their amplitude and length.
  const std::size_t np = crossings.size() - 1;
  std::vector<double> amp(np), len(np);
  for (std::size_t p = 0; p < np; ++p) {
    double plo = 1e300, phi = -1e300;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (t[k] < crossings[p] || t[k] > crossings[p + 1]) continue;
      plo = std::min(plo, s[k]);
      phi = std::max(phi, s[k]);
    }
    amp[p] = 0.5 * (phi - plo);
    len[p] = crossings[p + 1] - crossings[p];
  }
  std::size_t first = np - 1;
  while (first > 0 && std::abs(amp[first - 1] - amp[np - 1]) <= prm.tolerance * amp[np - 1] &&
         std::abs(len[first - 1] - len[np - 1]) <= prm.tolerance * len[np - 1]) {
    --first;
  }
  // Shedding that has died down (or noise that crossed the band once) is no shedding.
  if (*std::max_element(amp.begin() + static_cast<std::ptrdiff_t>(first), amp.end()) <
      prm.min_amplitude) {
    return a;
  }
  a.periodic = true;
  a.periods = static_cast<int>(np - first);
  a.window_start = crossings[first];
  a.window_end = crossings[np];
  a.cd_mean = time_mean(t, cd, a.window_start, a.window_end);
  a.cl_mean = time_mean(t, cl, a.window_start, a.window_end);
  const double s_mean = time_mean(t, s, a.window_start, a.window_end);
  double wlo = 1e300, whi = -1e300;
  std::vector<double> dev2(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    dev2[k] = (s[k] - s_mean) * (s[k] - s_mean);
    if (t[k] < a.window_start || t[k] > a.window_end) continue;
    wlo = std::min(wlo, s[k]);
    whi = std::max(whi, s[k]);
  }
  // The amplitude of the periodic lift: each period's half peak-to-peak, averaged over the
  // window's periods. The half-range over the whole window is one noisy peak's (of a weakly
  // compressible run's acoustic noise) and grows with the window; it is cl_peak_amplitude.
  double amp_sum = 0.0;
  for (std::size_t p = first; p < np; ++p) amp_sum += amp[p];
  a.cl_amplitude = amp_sum / static_cast<double>(np - first);
  a.cl_peak_amplitude = 0.5 * (whi - wlo);
  a.cl_rms = std::sqrt(time_mean(t, dev2, a.window_start, a.window_end));
  const double f = a.periods / (a.window_end - a.window_start);
  a.strouhal = f * prm.length / prm.velocity;
  return a;
}

nlohmann::json to_json(const CoefficientAnalysis& a) {
  nlohmann::json j = {
      {"periodic", a.periodic},
      {"cd_mean", a.cd_mean},
      {"cl_mean", a.cl_mean},
      {"cl_amplitude", a.cl_amplitude},
      {"cl_peak_amplitude", a.cl_peak_amplitude},
      {"cl_rms", a.cl_rms},
      {"strouhal", a.periodic ? nlohmann::json(a.strouhal) : nlohmann::json()},
      {"window", {{"start", a.window_start}, {"end", a.window_end}, {"periods", a.periods}}},
      {"cd_final", a.cd_final},
      {"cl_final", a.cl_final},
      {"final_window", {{"start", a.final_start}}},
  };
  return j;
}

}  // namespace sph
