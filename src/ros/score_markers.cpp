#include "synil/ros/score_markers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace synil {
namespace {

constexpr int kLegendSteps = 10;

visualization_msgs::Marker base(const FeedbackView& v, const char* ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header.frame_id = v.frameId;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.r = m.color.g = m.color.b = m.color.a = 1.0f;
  return m;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

// A point of the history plane: `across` metres to the screen's right (world -y) of the origin,
// `up` metres above it.
geometry_msgs::Point planePoint(const FeedbackView& v, double across, double up) {
  return point(v.historyOrigin[0], v.historyOrigin[1] - across, v.historyOrigin[2] + up);
}

// A legend label whose text ends at kLegendLabelWidth (TEXT_VIEW_FACING is centred on its
// position: shifted by half the longest line's approximate width, 0.6 text heights a character).
visualization_msgs::Marker label(const FeedbackView& v, int id, double up,
                                 const std::string& text) {
  visualization_msgs::Marker m =
      base(v, "synergy_legend", id, visualization_msgs::Marker::TEXT_VIEW_FACING);
  m.scale.z = 0.6 * v.textHeight;
  size_t longest = 0;
  for (size_t start = 0, end; start <= text.size(); start = end + 1) {
    end = std::min(text.find('\n', start), text.size());
    longest = std::max(longest, end - start);
  }
  m.pose.position = planePoint(v, kLegendLabelWidth - 0.3 * m.scale.z * longest, up);
  m.text = text;
  return m;
}

std::string format(const char* fmt, double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, value);
  return buf;
}

}  // namespace

std_msgs::ColorRGBA feedbackColor(double unit) {
  std_msgs::ColorRGBA c;
  c.a = 1.0f;
  if (std::isnan(unit)) {
    c.r = c.g = c.b = 0.6f;
    return c;
  }
  const double u = std::clamp(unit, 0.0, 1.0);
  c.r = static_cast<float>(std::min(1.0, 2.0 * (1.0 - u)));  // red .. yellow .. green
  c.g = static_cast<float>(std::min(1.0, 2.0 * u));
  c.b = 0.1f;
  return c;
}

double trailUnit(const FeedbackState& s, double scoreMin, double scoreMax) {
  if (!s.haveScore) return std::nan("");
  if (s.hasReference) return s.percentile / 100.0;
  return std::clamp((s.score - scoreMin) / (scoreMax - scoreMin), 0.0, 1.0);
}

std::string feedbackText(const FeedbackState& s) {
  if (!s.haveScore) return s.hasReference ? "synergy -\n(reference terms)" : "synergy -";
  if (!s.hasReference) return format("xi %.3f", s.score) + "\n(no reference)";
  return format("p %.0f ", s.percentile) + gradeName(s.grade) + format("\nxi %.3f", s.score);
}

visualization_msgs::Marker trailMarker(const FeedbackView& v,
                                       const std::vector<geometry_msgs::Point>& points,
                                       const std::vector<double>& units) {
  visualization_msgs::Marker m =
      base(v, "synergy_trail", 0, visualization_msgs::Marker::LINE_STRIP);
  m.scale.x = 0.006;
  m.points = points;
  for (size_t i = 0; i < points.size(); ++i)
    m.colors.push_back(feedbackColor(i < units.size() ? units[i] : std::nan("")));
  return m;
}

visualization_msgs::Marker textMarker(const FeedbackView& v, const FeedbackState& s, double unit) {
  visualization_msgs::Marker m =
      base(v, "synergy_score", 1, visualization_msgs::Marker::TEXT_VIEW_FACING);
  m.pose.position = point(v.textPosition[0], v.textPosition[1], v.textPosition[2]);
  m.scale.z = v.textHeight;
  if (s.hasReference &&
      s.haveScore) {  // the colour lightened: dark red on rviz's grey is hard to read
    const std_msgs::ColorRGBA c = feedbackColor(unit);
    m.color.r = 0.6f * c.r + 0.4f;
    m.color.g = 0.6f * c.g + 0.4f;
    m.color.b = 0.6f * c.b + 0.4f;
  }
  m.text = feedbackText(s);
  return m;
}

visualization_msgs::MarkerArray historyMarkers(const FeedbackView& v,
                                               const std::deque<double>& units,
                                               const FeedbackState& s) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker line =
      base(v, "synergy_history", 0, visualization_msgs::Marker::LINE_STRIP);
  line.scale.x = 0.005;
  const int n = std::max(2, v.historyLength);
  const size_t first = units.size() > static_cast<size_t>(n) ? units.size() - n : 0;
  for (size_t i = first; i < units.size(); ++i) {
    if (std::isnan(units[i])) continue;
    const double across =
        kHistoryPlotStart + kHistoryWidth * static_cast<double>(i - first) / (n - 1);
    line.points.push_back(planePoint(v, across, kHistoryHeight * std::clamp(units[i], 0.0, 1.0)));
    line.colors.push_back(feedbackColor(units[i]));
  }
  if (line.points.size() < 2) line.action = visualization_msgs::Marker::DELETE;
  out.markers.push_back(line);

  visualization_msgs::Marker frame =
      base(v, "synergy_history", 1, visualization_msgs::Marker::LINE_LIST);
  frame.scale.x = 0.002;
  frame.color.r = frame.color.g = frame.color.b = 0.8f;
  std::vector<double> levels{0.0, 1.0};
  if (s.hasReference) {
    levels.push_back(s.thresholds.lowPercent / 100.0);
    levels.push_back(1.0 - s.thresholds.highPercent / 100.0);
  }
  for (double level : levels) {
    frame.points.push_back(planePoint(v, kHistoryPlotStart, kHistoryHeight * level));
    frame.points.push_back(planePoint(v, kFeedbackPanelWidth, kHistoryHeight * level));
  }
  out.markers.push_back(frame);
  return out;
}

visualization_msgs::MarkerArray legendMarkers(const FeedbackView& v, const FeedbackState& s,
                                              double scoreMin, double scoreMax) {
  visualization_msgs::MarkerArray out;
  const double across = kLegendBarStart + 0.5 * kLegendBarWidth;
  visualization_msgs::Marker bar =
      base(v, "synergy_legend", 0, visualization_msgs::Marker::CUBE_LIST);
  const double step = kHistoryHeight / kLegendSteps;
  bar.scale.x = bar.scale.y = kLegendBarWidth;
  bar.scale.z = step;
  for (int i = 0; i < kLegendSteps; ++i) {
    const double unit = (i + 0.5) / kLegendSteps;
    bar.points.push_back(planePoint(v, across, unit * kHistoryHeight));
    bar.colors.push_back(feedbackColor(unit));
  }
  out.markers.push_back(bar);
  const double h = kHistoryHeight;
  const double gap = 0.6 * v.textHeight;  // a label's height: the end labels sit outside the bar
  if (s.hasReference) {
    const double low = s.thresholds.lowPercent, high = 100.0 - s.thresholds.highPercent;
    out.markers.push_back(label(v, 1, -gap, "p0"));
    out.markers.push_back(label(v, 2, h + gap, "p100"));
    out.markers.push_back(label(v, 3, h * low / 100.0, format("p%.0f low", low)));
    out.markers.push_back(label(v, 4, h * high / 100.0, format("p%.0f high", high)));
  } else {
    out.markers.push_back(label(v, 1, -gap, format("xi %.2f", scoreMin)));
    out.markers.push_back(label(v, 2, h + gap, format("xi %.2f", scoreMax)));
    for (int id : {3, 4}) {
      visualization_msgs::Marker gone = label(v, id, 0.0, "");
      gone.action = visualization_msgs::Marker::DELETE;
      out.markers.push_back(gone);
    }
  }
  return out;
}

}  // namespace synil
