#include "flightid/report/svg_plot.h"

#include <gtest/gtest.h>

namespace flightid {
namespace {

TEST(SvgPlot, NiceTicks) {
  EXPECT_EQ(NiceTicks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(NiceTicks(-0.013, 0.021, 4),
            (std::vector<double>{-0.01, 0, 0.01, 0.02}));
}

TEST(SvgPlot, AxesLabelsLegendAndEscaping) {
  LinePlot p;
  p.title = "alpha <measured>";
  p.x_label = "time (s)";
  p.y_label = "alpha (rad)";
  p.series = {{"measured", "#777", {0, 1, 2}, {0.0, 0.1, 0.05}}};
  const std::string svg = RenderSvg(p);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("time (s)"), std::string::npos);
  EXPECT_NE(svg.find("alpha (rad)"), std::string::npos);
  EXPECT_NE(svg.find("alpha &lt;measured&gt;"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(">measured</text>"), std::string::npos);
}

}  // namespace
}  // namespace flightid
