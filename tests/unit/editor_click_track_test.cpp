// The pen preview's performance track clicked as a person would (input
// scripts under Xvfb, editor_clicks.h): the playhead dragged to scrub the
// figure, the trim markers dragged and set at the playhead, the loop
// toggled, and the trimmed performance exported as BVH and saved as a trace.

#include <cmath>
#include <filesystem>
#include <iostream>

#include "editor_clicks.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/bvh.h"

namespace penmime {
namespace {

using nlohmann::json;

json track_at(double fraction) {
  return {{"widget", "Pen/track"}, {"at", {fraction, 0.5}}};
}

TEST_F(EditorClicks, ThePerformanceTrackScrubsTrimsLoopsAndExportsTheRange) {
  const std::string motion = (dir_ / "trimmed.bvh").string(),
                    trace = (dir_ / "trimmed.pen.csv").string();
  click(5, "Pen/Record");
  drag(10, "Viewport/view", {0.5, 0.8}, {0.5, 0.2}, 100);
  click(115, "Pen/Stop");
  state(118, "stopped");
  drag(120, "Pen/track", {0.2, 0.5}, {0.5, 0.5}, 10);
  state(134, "scrubbed");
  drag(136, "Pen/track", {0.5, 0.5}, {0.25, 0.5}, 10);
  state(150, "scrubbed back");
  at(153, {{"drag", {"Pen/in marker", track_at(0.3)}}, {"frames", 8}});
  state(165, "in dragged");
  at(167, {{"drag", {"Pen/out marker", track_at(0.8)}}, {"frames", 8}});
  state(179, "out dragged");
  click(181, track_at(0.4));
  click(184, "Pen/Set in");
  state(187, "set in");
  click(189, track_at(0.6));
  click(192, "Pen/Set out");
  state(195, "set out");
  click(197, "Pen/Loop");
  click(200, "Pen/Replay");
  const int loop_reports = 8;
  for (int k = 0; k < loop_reports; ++k) state(203 + 7 * k, "loop " + std::to_string(k));
  click(254, "Pen/Loop");
  click(257, "Pen/Replay");
  state(307, "held");
  type_into(309, "Pen/motion path", motion);
  click(316, "Pen/Export");
  state(319, "exported");
  type_into(321, "Pen/trace path", trace);
  click(328, "Pen/Save");
  state(331, "saved");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 10u + loop_reports) << r.output;

  const json& stopped = r.at.at("stopped")["performance"];
  const int frames = stopped["frames"];
  EXPECT_GT(frames, 150) << "1.8 s of stroke and 1 s to come to rest";
  EXPECT_EQ(stopped["in"], 0);
  EXPECT_EQ(stopped["out"], frames) << "untrimmed";
  const auto playhead = [&](const std::string& report) {
    return r.at.at(report)["performance"]["playhead"].get<double>();
  };
  const auto figure_time = [&](const std::string& report) {
    return r.at.at(report)["figure"]["time"].get<double>();
  };
  const auto ground_z = [&](const std::string& report) {
    return r.at.at(report)["figure"]["ground_position"][1].get<double>();
  };
  // Scrubbing holds the figure at the playhead's frame of the performance.
  EXPECT_EQ(r.at.at("scrubbed")["pen_source"], "replay");
  EXPECT_TRUE(r.at.at("scrubbed")["performance"]["held"].get<bool>());
  EXPECT_NEAR(playhead("scrubbed"), 0.5 * frames, 1.5);
  EXPECT_NEAR(figure_time("scrubbed"), playhead("scrubbed") / 60, 1e-6);
  EXPECT_NEAR(playhead("scrubbed back"), 0.25 * frames, 1.5);
  EXPECT_NEAR(figure_time("scrubbed back"), playhead("scrubbed back") / 60, 1e-6);
  EXPECT_GT(ground_z("scrubbed") - ground_z("scrubbed back"), 0.2)
      << "scrubbed back, the figure stands where it walked from";

  // Dragged markers trim, and the figure shows the frame a marker is at.
  const json& in_dragged = r.at.at("in dragged")["performance"];
  EXPECT_NEAR(in_dragged["in"].get<double>(), 0.3 * frames, 1.5);
  EXPECT_EQ(in_dragged["out"], frames);
  EXPECT_NEAR(playhead("in dragged"), in_dragged["in"].get<double>(), 1e-6);
  const json& out_dragged = r.at.at("out dragged")["performance"];
  EXPECT_EQ(out_dragged["in"], in_dragged["in"]);
  EXPECT_NEAR(out_dragged["out"].get<double>(), 0.8 * frames, 1.5);

  // Set in / Set out at the playhead.
  const json& trim = r.at.at("set out")["performance"];
  const int in = trim["in"], out = trim["out"];
  EXPECT_NEAR(in, 0.4 * frames, 1.5);
  EXPECT_NEAR(out, 0.6 * frames, 1.5);
  EXPECT_EQ(r.at.at("set in")["performance"]["in"], in);
  EXPECT_NEAR(figure_time("set in"), in / 60.0, 1e-6);

  // A looped replay stays within [in, out] and wraps from out to in.
  int wraps = 0;
  double last = in;
  for (int k = 0; k < loop_reports; ++k) {
    const std::string report = "loop " + std::to_string(k);
    EXPECT_TRUE(r.at.at(report)["performance"]["loop"].get<bool>());
    const double at = playhead(report);
    EXPECT_GE(at, in - 1e-6) << report;
    EXPECT_LT(at, out + 1) << report;
    EXPECT_NEAR(figure_time(report) * 60, std::floor(at + 1e-6), 1e-3) << report;
    if (at < last) ++wraps;
    last = at;
  }
  const int cycle = out - in + 1, played = 7 * (loop_reports - 1);
  // Reports 7 frames apart see each wrap as a step back.
  EXPECT_GE(wraps, played / cycle) << played << " frames of a " << cycle << "-frame loop";
  EXPECT_LE(wraps, played / cycle + 1) << played << " frames of a " << cycle << "-frame loop";
  // Without the loop the replay stops at out.
  EXPECT_FALSE(r.at.at("held")["performance"]["loop"].get<bool>());
  EXPECT_TRUE(r.at.at("held")["performance"]["held"].get<bool>());
  EXPECT_NEAR(playhead("held"), out, 1e-6);

  // The exported motion is the trim: its frames, from the pose at in.
  const Asset bvh = read_bvh(motion);
  ASSERT_EQ(bvh.clips.size(), 1u);
  const Clip& clip = bvh.clips[0];
  EXPECT_NEAR(clip.frame_count, out - in, 1) << r.at.at("exported")["status"];
  EXPECT_NEAR(clip.frame_time, 1.0 / 60, 1e-9);
  const Eigen::Vector3f root = clip.root_parent * clip.translation(0, 0);
  const json& at_in = r.at.at("set in")["figure"]["root"];
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_NEAR(root[axis], at_in[axis].get<double>(), 1e-3) << "axis " << axis;
  EXPECT_NE(r.at.at("exported")["status"].get<std::string>().find(std::to_string(clip.frame_count) +
                                                                  " frames"),
            std::string::npos)
      << r.at.at("exported")["status"];

  std::cout << "[ track ] " << frames << " frames, trim " << in << ".." << out << ", " << wraps
            << " wraps in " << played << " frames; exported " << clip.frame_count
            << " frames, first root off the pose at in by "
            << (root - Eigen::Vector3f(at_in[0], at_in[1], at_in[2])).norm() << " m\n";

  // The saved trace is the samples within the trim, from 0.
  const PenTraceResult written = read_pen_trace(trace);
  ASSERT_TRUE(written) << written.error << "; " << r.at.at("saved")["status"];
  ASSERT_FALSE(written.samples.empty());
  EXPECT_LT(written.samples.size(), r.at.at("saved")["performance_samples"].get<size_t>());
  EXPECT_DOUBLE_EQ(written.samples.front().t, 0);
  EXPECT_LE(written.samples.back().t, (out - in) / 60.0 + 1e-5);  // the trace's microseconds
  EXPECT_GE(written.samples.back().t, (out - in) / 60.0 - 2 / 60.0) << "a sample each frame";
  EXPECT_NE(r.at.at("saved")["status"].get<std::string>().find(
                std::to_string(written.samples.size()) + " samples"),
            std::string::npos)
      << r.at.at("saved")["status"];
}

}  // namespace
}  // namespace penmime
