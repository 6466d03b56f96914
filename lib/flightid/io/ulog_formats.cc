// Formats and subscriptions of the ULog parser
// (flightid/io/internal/ulog_parser.h; "ULog File Format", PX4 User Guide, and
// pyulog as the reference reader): the 'F' format definitions, their sizes
// with nesting and message size bounded, their fields flattened as pyulog
// does, and the 'A' subscriptions that make them topics.
#include <algorithm>
#include <string>
#include <unordered_set>
#include <utility>

#include "flightid/core/error.h"
#include "flightid/io/internal/ulog_parser.h"

namespace flightid::io::internal {

namespace {

bool IsPadding(std::string_view name) { return StartsWith(name, "_padding"); }

}  // namespace

bool SplitArrayType(std::string_view type,
                    std::string_view* base,
                    int* array_size) {
  const size_t open = type.find('[');
  if (open == std::string_view::npos) {
    *base = type;
    *array_size = 0;
    return true;
  }
  if (type.back() != ']' || open == 0) return false;
  const std::string_view digits = type.substr(open + 1, type.size() - open - 2);
  if (digits.empty() || digits.size() > 5) return false;
  int n = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
    n = 10 * n + (c - '0');
  }
  if (n < 1 || n > 65535) return false;
  *base = type.substr(0, open);
  *array_size = n;
  return true;
}

void Parser::Format(size_t pos, std::string_view payload) {
  const size_t colon = payload.find(':');
  if (colon == std::string_view::npos || colon == 0)
    Fail(pos, "format message 'F' has no \"name:\" before its fields");
  ULogFormat format;
  format.name = std::string(payload.substr(0, colon));
  if (format_index_.count(format.name)) {
    Fail(pos, "format '" + format.name + "' is defined twice (first at byte " +
                  std::to_string(format_pos_[format_index_[format.name]]) +
                  ")");
  }
  std::string_view rest = payload.substr(colon + 1);
  std::unordered_set<std::string> names;
  while (!rest.empty()) {
    size_t end = rest.find(';');
    if (end == std::string_view::npos) end = rest.size();
    const std::string_view field = rest.substr(0, end);
    rest.remove_prefix(std::min(rest.size(), end + 1));
    if (field.empty()) continue;
    const size_t space = field.find(' ');
    const std::string where = "format '" + format.name + "': field '" +
                              std::string(field.substr(0, 80)) + "'";
    if (space == std::string_view::npos || space == 0 ||
        space + 1 == field.size() ||
        field.find(' ', space + 1) != std::string_view::npos) {
      Fail(pos, where + " is not \"type name\"");
    }
    std::string_view base;
    ULogFormatField f;
    if (!SplitArrayType(field.substr(0, space), &base, &f.array_size))
      Fail(pos, where + " has a malformed array size (1 .. 65535)");
    f.type = std::string(base);
    f.name = std::string(field.substr(space + 1));
    if (f.name.find_first_of("[]") != std::string::npos) {
      Fail(pos, where +
                    ": an array size goes on the type (\"float[4] q\"), "
                    "not on the name");
    }
    if (!names.insert(f.name).second) {
      Fail(pos, "format '" + format.name + "' has two fields '" + f.name + "'");
    }
    format.fields.push_back(std::move(f));
  }
  if (format.fields.empty())
    Fail(pos, "format '" + format.name + "' has no fields");
  format_index_.emplace(format.name, file_.formats.size());
  format_pos_.push_back(pos);
  file_.formats.push_back(std::move(format));
}

// Size of a format (every field, padding included), with recursion and the
// size of a data message checked. sizes_: -1 unknown, -2 being computed.
int64_t Parser::FormatSize(size_t pos,
                           size_t format,
                           int depth,
                           std::vector<std::string>* chain) {
  if (sizes_[format] >= 0) return sizes_[format];
  const ULogFormat& f = file_.formats[format];
  chain->push_back(f.name);
  auto path = [chain]() {
    std::string s;
    for (const auto& n : *chain) s += (s.empty() ? "" : " -> ") + n;
    return s;
  };
  if (sizes_[format] == -2)
    Fail(pos, "format '" + f.name + "' contains itself (" + path() + ")");
  if (depth > kMaxNesting) {
    Fail(pos, "formats nest deeper than " + std::to_string(kMaxNesting) +
                  " levels (" + path() + ")");
  }
  sizes_[format] = -2;
  int64_t size = 0;
  for (const auto& field : f.fields) {
    ULogBasicType basic;
    int64_t element;
    if (FromString(field.type, &basic)) {
      element = SizeOf(basic);
    } else {
      auto it = format_index_.find(field.type);
      if (it == format_index_.end()) {
        Fail(pos, "format '" + f.name + "' (" + path() + "): field '" +
                      field.name + "' has the unknown type '" + field.type +
                      "'");
      }
      element = FormatSize(pos, it->second, depth + 1, chain);
    }
    size += element * std::max(field.array_size, 1);
    if (size > kLargestMessage) {
      Fail(pos, "format '" + f.name + "' (" + path() + ") is larger than " +
                    std::to_string(kLargestMessage) +
                    " bytes, the most a data message holds");
    }
  }
  chain->pop_back();
  sizes_[format] = size;
  return size;
}

// Flattening costs one unit per field made or nested element visited; the
// budget is the larger of the file's size and 2^20. A data message holds
// each of its fields in at least one byte, so a log whose topics carry data
// stays well within it; a small file subscribing to huge formats does not.
void Parser::Charge(size_t pos, int64_t units) {
  budget_ -= units;
  if (budget_ < 0) {
    Fail(pos,
         "the subscriptions so far expand to more fields than a file "
         "of " +
             std::to_string(bytes_.size()) +
             " bytes can carry data for (the limit is the larger of "
             "its size and 2^20)");
  }
}

// Appends the scalars of `format` at `offset`, names prefixed, padding
// skipped (pyulog's _parse_nested_type).
void Parser::Flatten(size_t pos,
                     size_t format,
                     const std::string& prefix,
                     int64_t offset,
                     std::vector<ULogField>* fields) {
  for (const auto& field : file_.formats[format].fields) {
    ULogBasicType basic;
    const bool is_basic = FromString(field.type, &basic);
    const size_t nested = is_basic ? 0 : format_index_.at(field.type);
    const int64_t element = is_basic ? SizeOf(basic) : sizes_[nested];
    const int count = std::max(field.array_size, 1);
    if (is_basic && IsPadding(field.name)) {
      offset += element * count;
      continue;
    }
    Charge(pos, count);
    for (int i = 0; i < count; ++i) {
      const std::string name =
          prefix + field.name +
          (field.array_size > 1 ? "[" + std::to_string(i) + "]" : "");
      if (is_basic) {
        fields->push_back({name, basic, static_cast<int>(offset)});
      } else {
        Flatten(pos, nested, name + ".", offset, fields);
      }
      offset += element;
    }
  }
}

const Parser::Layout& Parser::LayoutOf(size_t pos, size_t format) {
  auto cached = layouts_.find(format);
  if (cached != layouts_.end()) return cached->second;
  const ULogFormat& f = file_.formats[format];
  bool has_timestamp = false;
  for (const auto& field : f.fields) {
    has_timestamp |= field.name == "timestamp" && field.type == "uint64_t" &&
                     field.array_size == 0;
  }
  if (!has_timestamp) {
    Fail(pos, "format '" + f.name +
                  "' has no top-level field 'uint64_t timestamp', which "
                  "every logged topic has");
  }
  sizes_.resize(file_.formats.size(), -1);
  std::vector<std::string> chain;
  int64_t size = FormatSize(pos, format, 0, &chain);
  Layout layout;
  Flatten(pos, format, "", 0, &layout.fields);
  // pyulog drops the trailing top-level padding; PX4 does not write it.
  for (auto field = f.fields.rbegin();
       field != f.fields.rend() && IsPadding(field->name); ++field) {
    ULogBasicType basic;
    const int64_t element = FromString(field->type, &basic)
                                ? SizeOf(basic)
                                : sizes_[format_index_.at(field->type)];
    size -= element * std::max(field->array_size, 1);
  }
  layout.message_size = static_cast<int>(size);
  for (const auto& field : layout.fields) {
    if (field.name == "timestamp") layout.timestamp_offset = field.offset;
  }
  return layouts_.emplace(format, std::move(layout)).first->second;
}

void Parser::Subscribe(size_t pos, std::string_view payload) {
  if (payload.size() < 4) {
    Fail(pos, "subscription message 'A' has " + std::to_string(payload.size()) +
                  " bytes, fewer than 4 (multi id, msg id, a name)");
  }
  const int multi_id = static_cast<unsigned char>(payload[0]);
  const uint16_t msg_id = LoadUnsigned<uint16_t>(payload.data() + 1);
  const std::string name(payload.substr(3));
  auto format = format_index_.find(name);
  if (format == format_index_.end())
    Fail(pos, "subscription to the unknown format '" + name + "'");
  if (TopicOf(msg_id) != kNoTopic) {
    const ULogTopic& other = file_.topics[TopicOf(msg_id)];
    Fail(pos, "subscription of '" + name + "' with msg id " +
                  std::to_string(msg_id) + ", which '" + other.Label() +
                  "' holds (no 'R' message removed it)");
  }
  const auto key = std::make_pair(name, multi_id);
  auto existing = topic_index_.find(key);
  if (existing != topic_index_.end()) {
    // The same topic subscribed again after an 'R': its data continue.
    TopicState& state = state_[existing->second];
    if (state.msg_id >= 0) {
      Fail(pos, "'" + file_.topics[existing->second].Label() +
                    "' is subscribed twice (msg ids " +
                    std::to_string(state.msg_id) + " and " +
                    std::to_string(msg_id) + ")");
    }
    state.msg_id = msg_id;
    SetTopic(msg_id, existing->second);
    return;
  }
  const Layout& layout = LayoutOf(pos, format->second);
  Charge(pos, static_cast<int64_t>(layout.fields.size()));
  ULogTopic topic;
  topic.name = name;
  topic.multi_id = multi_id;
  topic.fields = layout.fields;
  topic.message_size = layout.message_size;
  TopicState state;
  state.timestamp_offset = layout.timestamp_offset;
  state.decode = options_.topics.empty() ||
                 std::find(options_.topics.begin(), options_.topics.end(),
                           name) != options_.topics.end();
  state.msg_id = msg_id;
  topic_index_.emplace(key, file_.topics.size());
  SetTopic(msg_id, file_.topics.size());
  file_.topics.push_back(std::move(topic));
  state_.push_back(std::move(state));
}

}  // namespace flightid::io::internal
