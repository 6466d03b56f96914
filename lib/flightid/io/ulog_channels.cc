// A FlightLog from the topics of a ULog file (flightid/io/ulog.h): channels
// "topic.field" or "topic@N.field" resolved against the log, Euler angles
// derived from the PX4 attitude quaternion, topics on one clock taken as they
// are and topics on several clocks interpolated onto one uniform grid.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/frames/rotations.h"
#include "flightid/io/ulog.h"

namespace flightid::io {

namespace {

// One channel asked of FlightLogFromULog.
struct ChannelSource {
  std::string label;  // the FlightLog column
  const ULogTopic* topic = nullptr;
  int field = -1;          // a field of the topic, or -1 for an Euler angle
  int euler = -1;          // 0 phi, 1 theta, 2 psi
  std::array<int, 4> q{};  // the fields q[0] .. q[3] (w, x, y, z)
};

std::string Rate(const ULogTopic& topic) {
  const size_t n = topic.points();
  const double span = n < 2 ? 0.0
                            : static_cast<double>(topic.timestamps_us.back() -
                                                  topic.timestamps_us.front()) *
                                  1e-6;
  const double hz = span > 0 ? static_cast<double>(n - 1) / span : 0.0;
  return topic.Label() + " (" + FormatNumber("%.1f", hz) + " Hz, " +
         std::to_string(n) + " samples)";
}

ChannelSource Resolve(const ULogFile& file, const std::string& channel) {
  auto fail = [&](const std::string& what) {
    throw InputError(file.path, 0, 0, "channel '" + channel + "': " + what);
  };
  const size_t dot = channel.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == channel.size())
    fail("not \"topic.field\" or \"topic@N.field\"");
  std::string name = channel.substr(0, dot);
  const std::string field = channel.substr(dot + 1);
  int multi_id = 0;
  const size_t at = name.find('@');
  if (at != std::string::npos) {
    const std::string digits = name.substr(at + 1);
    int n = 0;
    const auto r =
        std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (digits.empty() || r.ec != std::errc() ||
        r.ptr != digits.data() + digits.size() || n < 0 || n > 255)
      fail("the multi id after '@' is not 0 .. 255");
    multi_id = n;
    name = name.substr(0, at);
  }
  ChannelSource source;
  source.topic = file.FindTopic(name, multi_id);
  if (source.topic == nullptr) {
    std::string labels;
    for (const auto& t : file.topics) {
      if (t.points() == 0) continue;
      if (labels.size() > 600) {
        labels += ", ...";
        break;
      }
      labels += (labels.empty() ? "" : ", ") + t.Label();
    }
    fail("the log has no topic " + name +
         (multi_id ? " with multi id " + std::to_string(multi_id) : "") +
         " (topics with data: " + labels + ")");
  }
  const ULogTopic& topic = *source.topic;
  source.label = topic.Label() + "." + field;
  if (topic.points() == 0) fail("topic " + topic.Label() + " has no data");
  if (topic.values.empty()) {
    fail("topic " + topic.Label() +
         " was not decoded (it is not in ULogReadOptions::topics)");
  }
  source.field = topic.Find(field);
  if (source.field >= 0) return source;
  static const char* kAngles[] = {"phi", "theta", "psi"};
  for (int a = 0; a < 3; ++a) {
    if (field != kAngles[a]) continue;
    for (int k = 0; k < 4; ++k) {
      source.q[static_cast<size_t>(k)] =
          topic.Find("q[" + std::to_string(k) + "]");
      if (source.q[static_cast<size_t>(k)] < 0) {
        fail("topic " + topic.Label() + " has no field " + field +
             " and no quaternion q[0..3] to derive it from");
      }
    }
    source.euler = a;
    return source;
  }
  std::string fields;
  for (const auto& f : topic.fields) {
    if (fields.size() > 400) {
      fields += ", ...";
      break;
    }
    fields += (fields.empty() ? "" : ", ") + f.name;
  }
  fail("topic " + topic.Label() + " has no field " + field +
       " (fields: " + fields + ")");
  return source;
}

// phi, theta or psi of the PX4 quaternion (w, x, y, z); NaN when it is zero
// or not finite.
double EulerAngle(double w, double x, double y, double z, int angle) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!(norm > 1e-6) || !std::isfinite(norm))
    return std::numeric_limits<double>::quiet_NaN();
  return EulerFromQuaternion(q.normalized())[angle];
}

}  // namespace

bool ULogChannelOptions::Check(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (channels.empty()) return fail("no channels asked");
  if (!std::isfinite(resample_hz) || resample_hz < 0)
    return fail("resample_hz must be 0 (off) or a positive rate");
  if (resample_hz > 1e6)
    return fail("resample_hz over 1 MHz (the ULog clock counts microseconds)");
  return true;
}

ULogChannels FlightLogFromULog(const ULogFile& file,
                               const ULogChannelOptions& options) {
  std::string why;
  if (!options.Check(&why))
    throw InputError(file.path, 0, 0, "ULog channels: " + why);
  std::vector<ChannelSource> sources;
  for (const auto& c : options.channels) {
    sources.push_back(Resolve(file, c));
    for (size_t i = 0; i + 1 < sources.size(); ++i) {
      if (sources[i].label == sources.back().label) {
        throw InputError(
            file.path, 0, 0,
            "channel '" + sources.back().label + "' is asked twice");
      }
    }
  }
  // The clocks: topics in order of first use.
  std::vector<const ULogTopic*> clocks;
  for (const auto& s : sources) {
    if (std::find(clocks.begin(), clocks.end(), s.topic) == clocks.end())
      clocks.push_back(s.topic);
  }
  const bool resample = options.resample_hz > 0;
  bool shared = true;
  for (const ULogTopic* t : clocks)
    shared &= t->timestamps_us == clocks.front()->timestamps_us;
  if (!shared && !resample) {
    std::string rates;
    for (const ULogTopic* t : clocks)
      rates += (rates.empty() ? "" : ", ") + Rate(*t);
    throw InputError(file.path, 0, 0,
                     "channels from topics with different clocks: " + rates +
                         "; set resample_hz > 0 to interpolate them onto one "
                         "uniform grid");
  }
  ULogChannels out;
  FlightLog& log = out.log;
  log.path = file.path;
  log.columns.push_back("time_s");
  for (const auto& s : sources) log.columns.push_back(s.label);
  log.data.resize(log.columns.size());
  if (!resample) {
    const std::vector<uint64_t>& stamps = clocks.front()->timestamps_us;
    const size_t n = stamps.size();
    out.start_timestamp_us = stamps.front();
    log.data[0].resize(n);
    for (size_t k = 0; k < n; ++k) {
      log.data[0][k] = (static_cast<double>(stamps[k]) -
                        static_cast<double>(out.start_timestamp_us)) *
                       1e-6;
    }
    for (size_t c = 0; c < sources.size(); ++c) {
      const ChannelSource& s = sources[c];
      const auto& v = s.topic->values;
      std::vector<double>& column = log.data[c + 1];
      if (s.field >= 0) {
        column = v[static_cast<size_t>(s.field)];
        continue;
      }
      column.resize(n);
      for (size_t k = 0; k < n; ++k) {
        column[k] = EulerAngle(v[static_cast<size_t>(s.q[0])][k],
                               v[static_cast<size_t>(s.q[1])][k],
                               v[static_cast<size_t>(s.q[2])][k],
                               v[static_cast<size_t>(s.q[3])][k], s.euler);
      }
    }
  } else {
    double begin = -std::numeric_limits<double>::infinity();
    double end = std::numeric_limits<double>::infinity();
    for (const ULogTopic* t : clocks) {
      const auto& ts = t->timestamps_us;
      if (ts.size() < 2) {
        throw InputError(
            file.path, 0, 0,
            "topic " + t->Label() + " has one sample; interpolation needs two");
      }
      for (size_t k = 1; k < ts.size(); ++k) {
        if (ts[k] <= ts[k - 1]) {
          throw InputError(file.path, 0, 0,
                           "topic " + t->Label() +
                               ": timestamps do not increase at sample " +
                               std::to_string(k + 1) + " (" +
                               std::to_string(ts[k - 1]) + " us, then " +
                               std::to_string(ts[k]) +
                               " us), so it cannot be interpolated");
        }
      }
      begin = std::max(begin, static_cast<double>(ts.front()));
      end = std::min(end, static_cast<double>(ts.back()));
    }
    std::string rates;
    for (const ULogTopic* t : clocks)
      rates += (rates.empty() ? "" : ", ") + Rate(*t);
    if (!(end > begin)) {
      throw InputError(file.path, 0, 0,
                       "the topics do not overlap in time: " + rates);
    }
    const double step_us = 1e6 / options.resample_hz;
    const double steps = std::floor((end - begin) / step_us + 1e-9);
    // 10^7 samples: 80 MB per channel, 2.7 h at 1 kHz.
    if (steps + 1 > 1e7) {
      throw InputError(
          file.path, 0, 0,
          "resampling at " + FormatNumber("%g", options.resample_hz) +
              " Hz over " + FormatNumber("%.1f", (end - begin) * 1e-6) +
              " s gives " + FormatNumber("%.0f", steps + 1) +
              " samples, over the limit of 10^7; choose a lower rate");
    }
    const size_t n = static_cast<size_t>(steps) + 1;
    out.start_timestamp_us = static_cast<uint64_t>(begin);
    log.data[0].resize(n);
    for (size_t k = 0; k < n; ++k)
      log.data[0][k] = static_cast<double>(k) * step_us * 1e-6;
    // Per clock: the sample before each grid time and the weight of the one
    // after it.
    for (const ULogTopic* t : clocks) {
      const auto& ts = t->timestamps_us;
      std::vector<size_t> index(n);
      std::vector<double> weight(n);
      size_t j = 0;
      for (size_t k = 0; k < n; ++k) {
        const double time = begin + static_cast<double>(k) * step_us;
        while (j + 2 < ts.size() && static_cast<double>(ts[j + 1]) <= time) ++j;
        const double t0 = static_cast<double>(ts[j]);
        const double t1 = static_cast<double>(ts[j + 1]);
        index[k] = j;
        weight[k] = std::clamp((time - t0) / (t1 - t0), 0.0, 1.0);
      }
      for (size_t c = 0; c < sources.size(); ++c) {
        const ChannelSource& s = sources[c];
        if (s.topic != t) continue;
        const auto& v = s.topic->values;
        std::vector<double>& column = log.data[c + 1];
        column.resize(n);
        if (s.field >= 0) {
          const auto& x = v[static_cast<size_t>(s.field)];
          for (size_t k = 0; k < n; ++k) {
            column[k] =
                x[index[k]] + weight[k] * (x[index[k] + 1] - x[index[k]]);
          }
          continue;
        }
        // The quaternion interpolated (q and -q are one attitude: the later
        // one is taken with the sign nearer the earlier), then its angles.
        for (size_t k = 0; k < n; ++k) {
          const size_t a = index[k];
          double qa[4], qb[4], dot = 0;
          for (size_t i = 0; i < 4; ++i) {
            qa[i] = v[static_cast<size_t>(s.q[i])][a];
            qb[i] = v[static_cast<size_t>(s.q[i])][a + 1];
            dot += qa[i] * qb[i];
          }
          const double sign = dot < 0 ? -1.0 : 1.0;
          double q[4];
          for (size_t i = 0; i < 4; ++i)
            q[i] = qa[i] + weight[k] * (sign * qb[i] - qa[i]);
          column[k] = EulerAngle(q[0], q[1], q[2], q[3], s.euler);
        }
      }
    }
    out.notes.push_back("resampled to " +
                        FormatNumber("%g", options.resample_hz) +
                        " Hz by linear interpolation over the span common to " +
                        rates + ": " + std::to_string(n) + " samples");
  }
  log.line_of_row.resize(log.data[0].size());
  std::iota(log.line_of_row.begin(), log.line_of_row.end(), 1);
  for (const auto& d : file.dropouts) {
    const double t = (static_cast<double>(d.timestamp_us) -
                      static_cast<double>(out.start_timestamp_us)) *
                     1e-6;
    out.notes.push_back("time_s = " + FormatNumber("%.3f", t) +
                        ": the logger lost " + std::to_string(d.duration_ms) +
                        " ms of data (dropout)");
  }
  return out;
}

}  // namespace flightid::io
