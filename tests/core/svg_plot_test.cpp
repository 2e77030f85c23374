// The plotting layer: a legend never lies on the data (inside a corner only where no mark touches it,
// else beside the plot), and a log axis in decades.
#include "core/svg_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <string>

namespace finforge {
namespace {

// The legend box's x and the picture's width, read back from the SVG.
struct Drawn {
  double legend_x = -1, width = -1;
};

Drawn drawn(const std::string& svg) {
  Drawn d;
  std::smatch m;
  if (std::regex_search(svg, m, std::regex("<rect x=\"([-0-9.e]+)\"[^>]*class=\"legend\"")))
    d.legend_x = std::stod(m[1]);
  if (std::regex_search(svg, m, std::regex("<svg [^>]*width=\"([0-9.]+)\""))) d.width = std::stod(m[1]);
  return d;
}

PlotSpec chart(std::vector<PlotSeries> series) {
  PlotSpec spec;
  spec.title = "t";
  spec.x_label = "x, m";
  spec.y_label = "y, m";
  spec.series = std::move(series);
  return spec;
}

TEST(SvgPlot, TheLegendTakesAFreeCornerOfThePlot) {
  // Rising to the right: the top right is taken, the top left is free.
  const Drawn d = drawn(render_svg(chart({{"rising", {0, 10}, {0, 5}, {}, "#d62728"}})));
  EXPECT_EQ(d.width, 640);
  EXPECT_EQ(d.legend_x, 70 + 4);
}

TEST(SvgPlot, ALegendThatEveryCornerWouldHideGoesBesideThePlot) {
  // Error bars down both sides cross all four corners with no marker in any of them (a count of the
  // points inside would have put the legend on the bars).
  PlotSeries bars{"measured", {0, 10}, {5, 5}, {5, 5}, "#1f77b4", false, 0};
  const Drawn d = drawn(render_svg(chart({bars})));
  EXPECT_GT(d.width, 640);
  EXPECT_GE(d.legend_x, 640 - 20);  // right of the plot frame
  // A scatter over the whole plot likewise.
  PlotSeries cloud{"every design", {}, {}, {}, "#2ca02c", false, 2.0};
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) cloud.x.push_back(i), cloud.y.push_back(j);
  EXPECT_GE(drawn(render_svg(chart({cloud}))).legend_x, 640 - 20);
}

TEST(SvgPlot, ALogAxisIsInDecadesAndLeavesOutWhatItCannotShow) {
  PlotSpec spec = chart({{"EI", {0, 1, 2, 3}, {1e-3, 0.0, 1.0, 50.0}, {}, "#d62728"}});
  spec.log_y = true;
  const std::string svg = render_svg(spec);
  for (const char* tick : {">0.001<", ">0.01<", ">0.1<", ">1<", ">10<", ">100<"})
    EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  EXPECT_EQ(svg.find(">1000<"), std::string::npos);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("points=\"([^\"]*)\"")));
  EXPECT_EQ(std::count(m[1].first, m[1].second, ','), 3);  // the zero is not a vertex
}

}  // namespace
}  // namespace finforge
