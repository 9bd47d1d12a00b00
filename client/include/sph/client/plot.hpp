// The plots of validation reports: common/'s plot module (sph/plot.hpp), named here.
#pragma once

#include "sph/plot.hpp"

namespace sph::client {

using sph::Figure;
using sph::PlotBand;
using sph::PlotSeries;
using sph::write_plot;

}  // namespace sph::client
