#pragma once
// The plots of `penmime metrics --report`: requested and achieved speed,
// blend weights and foot heights with contact bars over the measured run,
// as hand-written SVG (alone, or inline in an HTML page).

#include <string>

#include "penmime/pipeline/motion_metrics.h"

namespace penmime::cli {

std::string metrics_report_svg(const RunMeasures& run, const std::string& title);
std::string metrics_report_html(const RunMeasures& run, const std::string& title);

}  // namespace penmime::cli
