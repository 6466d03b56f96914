// The message stream of the ULog parser (flightid/io/internal/ulog_parser.h;
// "ULog File Format", PX4 User Guide, and pyulog as the reference reader):
// the header, the flag bits and their appended-data sections, info,
// parameters, data records, logged strings, sync and dropouts, then the
// fields of every data message decoded into their columns.
#include "flightid/io/internal/ulog_parser.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

#include "flightid/core/error.h"

namespace flightid::io::internal {

namespace {

// The field at `offset` of `count` data messages starting at `starts`.
template <ULogBasicType kType>
void DecodeRows(const char* base,
                const size_t* starts,
                size_t count,
                size_t offset,
                double* out) {
  for (size_t r = 0; r < count; ++r)
    out[r] = LoadAsDouble(kType, base + starts[r] + offset);
}

void DecodeRows(ULogBasicType type,
                const char* base,
                const size_t* starts,
                size_t count,
                size_t offset,
                double* out) {
  switch (type) {
#define FLIGHTID_ULOG_DECODE(T)                                     \
  case ULogBasicType::T:                                            \
    DecodeRows<ULogBasicType::T>(base, starts, count, offset, out); \
    break;
    FLIGHTID_ULOG_DECODE(kInt8)
    FLIGHTID_ULOG_DECODE(kUInt8)
    FLIGHTID_ULOG_DECODE(kInt16)
    FLIGHTID_ULOG_DECODE(kUInt16)
    FLIGHTID_ULOG_DECODE(kInt32)
    FLIGHTID_ULOG_DECODE(kUInt32)
    FLIGHTID_ULOG_DECODE(kInt64)
    FLIGHTID_ULOG_DECODE(kUInt64)
    FLIGHTID_ULOG_DECODE(kFloat)
    FLIGHTID_ULOG_DECODE(kDouble)
    FLIGHTID_ULOG_DECODE(kBool)
    FLIGHTID_ULOG_DECODE(kChar)
#undef FLIGHTID_ULOG_DECODE
  }
}

std::string TypeName(uint8_t type) {
  if (type >= 0x20 && type < 0x7f) return std::string("'") + char(type) + "'";
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02x", type);
  return buffer;
}

}  // namespace

ULogFile Parser::Parse() {
  Header();
  size_t pos = kHeaderSize;
  // Sections: the log up to the first appended offset, then each appended
  // part up to the next offset, the last one up to the end of the file.
  size_t section = 0;  // index of the next appended offset
  size_t section_end = bytes_.size();
  while (pos < bytes_.size()) {
    if (pos == section_end) {
      ++section;
      section_end = section < appended_.size()
                        ? static_cast<size_t>(appended_[section])
                        : bytes_.size();
      continue;
    }
    const size_t left = section_end - pos;
    const bool cut_by_append = section_end != bytes_.size();
    if (left < kMessageHeaderSize) {
      Cut(pos, "message header", kMessageHeaderSize, left, section_end);
      if (!cut_by_append) break;
      pos = section_end;
      continue;
    }
    const size_t size = LoadUnsigned<uint16_t>(bytes_.data() + pos);
    const uint8_t type = static_cast<uint8_t>(bytes_[pos + 2]);
    if (size == 0) {
      Fail(pos, "message of type " + TypeName(type) +
                    " has size 0 (no ULog message is empty: the file is "
                    "corrupt)");
    }
    if (size > left - kMessageHeaderSize) {
      Cut(pos, "message of type " + TypeName(type), size,
          left - kMessageHeaderSize, section_end);
      if (!cut_by_append) break;
      pos = section_end;
      continue;
    }
    Message(type, pos, bytes_.substr(pos + kMessageHeaderSize, size));
    pos += kMessageHeaderSize + size;
    if (type == 'B' && !appended_.empty()) {
      if (pos > appended_.front()) {
        Fail(kHeaderSize, "appended-data offset " +
                              std::to_string(appended_.front()) +
                              " lies inside the flag bits message");
      }
      section_end = static_cast<size_t>(appended_.front());
    }
  }
  for (const auto& [type, count_and_first] : unknown_types_) {
    file_.notes.push_back(std::to_string(count_and_first.first) +
                          " message(s) of unknown type " + TypeName(type) +
                          " skipped (first at byte " +
                          std::to_string(count_and_first.second) + ")");
  }
  Decode();
  return std::move(file_);
}

[[noreturn]] void Parser::Fail(size_t offset, const std::string& what) const {
  throw InputError(file_.path, 0, 0,
                   "byte " + std::to_string(offset) + ": " + what);
}

// A message (or its header) that runs past `section_end`: the end of the
// file (an error unless allow_cut_end) or an appended-data offset (a message
// cut when the data were appended, dropped).
void Parser::Cut(size_t pos,
                 const std::string& what,
                 size_t size,
                 size_t left,
                 size_t section_end) {
  const std::string sizes = "(size " + std::to_string(size) + ", " +
                            std::to_string(left) + " bytes left)";
  if (section_end != bytes_.size()) {
    file_.notes.push_back("byte " + std::to_string(pos) + ": " + what +
                          " is cut by the data appended at byte " +
                          std::to_string(section_end) + " " + sizes +
                          "; dropped");
    return;
  }
  if (!options_.allow_cut_end)
    Fail(pos, what + " runs past the end of the file " + sizes);
  file_.notes.push_back("byte " + std::to_string(pos) + ": " + what +
                        " is cut by the end of the file " + sizes +
                        "; dropped");
}

void Parser::Header() {
  if (bytes_.size() < kHeaderSize) {
    Fail(0, "the file has " + std::to_string(bytes_.size()) +
                " bytes, fewer than the 16 of a ULog header");
  }
  if (std::memcmp(bytes_.data(), kMagic, sizeof kMagic) != 0)
    Fail(0, "not a ULog file (the magic bytes 'ULog' 01 12 35 are missing)");
  file_.version = static_cast<unsigned char>(bytes_[7]);
  file_.start_timestamp_us = LoadUnsigned<uint64_t>(bytes_.data() + 8);
  file_.last_timestamp_us = file_.start_timestamp_us;
}

void Parser::Message(uint8_t type, size_t pos, std::string_view payload) {
  switch (type) {
    case 'B':
      FlagBits(pos, payload);
      break;
    case 'F':
      Format(pos, payload);
      break;
    case 'I': {
      ULogInfo info;
      Value(pos, "info", payload, &info.key, &info.value);
      auto it = info_index_.find(info.key);
      if (it == info_index_.end()) {
        info_index_.emplace(info.key, file_.info.size());
        file_.info.push_back(std::move(info));
      } else {
        file_.info[it->second].value = std::move(info.value);
      }
      break;
    }
    case 'M':
      MultiInfo(pos, payload);
      break;
    case 'P': {
      ULogParameter p;
      Value(pos, "parameter", payload, &p.name, &p.value);
      if (in_data_) {
        file_.parameter_changes.push_back(
            {file_.last_timestamp_us, std::move(p.name), std::move(p.value)});
      } else {
        auto it = parameter_index_.find(p.name);
        if (it == parameter_index_.end()) {
          parameter_index_.emplace(p.name, file_.parameters.size());
          file_.parameters.push_back(std::move(p));
        } else {
          file_.parameters[it->second].value = std::move(p.value);
        }
      }
      break;
    }
    case 'Q': {
      if (payload.size() < 2)
        Fail(pos, "parameter default message 'Q' is shorter than 2 bytes");
      ULogParameterDefault d;
      d.default_types = static_cast<unsigned char>(payload[0]);
      Value(pos, "parameter default", payload.substr(1), &d.name, &d.value);
      file_.parameter_defaults.push_back(std::move(d));
      break;
    }
    case 'A':
      in_data_ = true;
      Subscribe(pos, payload);
      break;
    case 'R': {
      if (payload.size() != 2) {
        Fail(pos, "removal message 'R' has " + std::to_string(payload.size()) +
                      " bytes, not 2");
      }
      const uint16_t msg_id = LoadUnsigned<uint16_t>(payload.data());
      const size_t t = TopicOf(msg_id);
      if (t == kNoTopic) {
        file_.notes.push_back("byte " + std::to_string(pos) +
                              ": removal of msg id " + std::to_string(msg_id) +
                              ", which is not subscribed; ignored");
      } else {
        state_[t].msg_id = -1;
        SetTopic(msg_id, kNoTopic);
      }
      break;
    }
    case 'D':
      in_data_ = true;
      Data(pos, payload);
      break;
    case 'L':
    case 'C':
      in_data_ = true;
      Logged(type, pos, payload);
      break;
    case 'S':
      if (payload.size() != sizeof kSyncMagic ||
          std::memcmp(payload.data(), kSyncMagic, sizeof kSyncMagic) != 0) {
        Fail(pos,
             "sync message 'S' is not the 8 sync bytes 2f 73 13 20 25 "
             "0c bb 12");
      }
      ++file_.sync_messages;
      break;
    case 'O':
      if (payload.size() != 2) {
        Fail(pos, "dropout message 'O' has " + std::to_string(payload.size()) +
                      " bytes, not 2");
      }
      file_.dropouts.push_back(
          {file_.last_timestamp_us,
           static_cast<int>(LoadUnsigned<uint16_t>(payload.data()))});
      break;
    default: {
      auto& [count, first] = unknown_types_[type];
      if (count++ == 0) first = pos;
    }
  }
}

void Parser::FlagBits(size_t pos, std::string_view payload) {
  if (pos != kHeaderSize) {
    Fail(pos,
         "flag bits message 'B' after the first message (it must "
         "follow the header)");
  }
  if (payload.size() < 40) {
    Fail(pos, "flag bits message 'B' has " + std::to_string(payload.size()) +
                  " bytes, fewer than 40");
  }
  for (int i = 0; i < 8; ++i) {
    file_.compat_flags[static_cast<size_t>(i)] =
        static_cast<uint8_t>(payload[static_cast<size_t>(i)]);
    file_.incompat_flags[static_cast<size_t>(i)] =
        static_cast<uint8_t>(payload[static_cast<size_t>(8 + i)]);
  }
  bool unknown = (file_.incompat_flags[0] & ~1u) != 0;
  for (size_t i = 1; i < 8; ++i) unknown |= file_.incompat_flags[i] != 0;
  if (unknown) {
    std::string flags;
    for (uint8_t f : file_.incompat_flags) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, " %02x", f);
      flags += buffer;
    }
    Fail(pos, "unknown incompatible flag bits (incompat_flags" + flags +
                  "): the file needs a reader that knows them");
  }
  std::vector<uint64_t> offsets;
  for (size_t i = 0; i < 3; ++i)
    offsets.push_back(LoadUnsigned<uint64_t>(payload.data() + 16 + 8 * i));
  while (!offsets.empty() && offsets.back() == 0) offsets.pop_back();
  const bool appended = (file_.incompat_flags[0] & 1u) != 0;
  if (!appended) {
    if (!offsets.empty()) {
      file_.notes.push_back(
          "appended-data offsets are set but the appended-data flag is "
          "not; the offsets are ignored");
    }
    return;
  }
  for (size_t i = 0; i < offsets.size(); ++i) {
    if (offsets[i] > bytes_.size() || (i > 0 && offsets[i] <= offsets[i - 1]) ||
        offsets[i] == 0) {
      Fail(pos, "appended-data offset " + std::to_string(offsets[i]) +
                    " is not within the file (" +
                    std::to_string(bytes_.size()) +
                    " bytes) and after the previous offset");
    }
  }
  file_.appended_offsets = offsets;
  appended_ = offsets;
}

// "key_len, type key, value" of 'I', 'M' (after is_continued), 'P', 'Q'
// (after default_types).
void Parser::Value(size_t pos,
                   const std::string& what,
                   std::string_view payload,
                   std::string* key,
                   ULogValue* value) {
  const size_t key_length =
      payload.empty() ? 0 : static_cast<unsigned char>(payload[0]);
  if (payload.empty() || key_length + 1 > payload.size()) {
    Fail(pos, what + " message: its key (" + std::to_string(key_length) +
                  " bytes) runs past the message (" +
                  std::to_string(payload.size()) + " bytes)");
  }
  const std::string_view type_key = payload.substr(1, key_length);
  const size_t space = type_key.find(' ');
  if (space == std::string_view::npos || space == 0 ||
      space + 1 == type_key.size()) {
    Fail(pos,
         what + " key '" + std::string(type_key) + "' is not \"type name\"");
  }
  value->type = std::string(type_key.substr(0, space));
  *key = std::string(type_key.substr(space + 1));
  value->bytes = std::string(payload.substr(1 + key_length));
  if (value->IsText()) return;
  // Numbers must have the size of their type; other types stay bytes.
  std::string_view base;
  int count = 0;
  ULogBasicType basic;
  if (SplitArrayType(value->type, &base, &count) && FromString(base, &basic)) {
    const size_t expected = static_cast<size_t>(SizeOf(basic)) *
                            static_cast<size_t>(std::max(count, 1));
    if (value->bytes.size() != expected) {
      Fail(pos, what + " '" + *key + "' of type " + value->type + " has " +
                    std::to_string(value->bytes.size()) + " bytes, not " +
                    std::to_string(expected));
    }
  }
}

void Parser::MultiInfo(size_t pos, std::string_view payload) {
  if (payload.size() < 2)
    Fail(pos, "multi-info message 'M' is shorter than 2 bytes");
  const bool continued = payload[0] != 0;
  std::string key;
  ULogValue value;
  Value(pos, "multi-info", payload.substr(1), &key, &value);
  auto it = multi_index_.find(key);
  if (it == multi_index_.end()) {
    multi_index_.emplace(key, file_.multi_info.size());
    file_.multi_info.push_back({key, {{std::move(value)}}});
    return;
  }
  auto& entries = file_.multi_info[it->second].entries;
  if (continued) {
    entries.back().push_back(std::move(value));
  } else {
    entries.push_back({std::move(value)});
  }
}

void Parser::Data(size_t pos, std::string_view payload) {
  if (payload.size() < 2)
    Fail(pos, "data message 'D' is shorter than its 2-byte msg id");
  const uint16_t msg_id = LoadUnsigned<uint16_t>(payload.data());
  const size_t t = TopicOf(msg_id);
  if (t == kNoTopic) {
    Fail(pos, "data message for msg id " + std::to_string(msg_id) +
                  ", which no 'A' message subscribed");
  }
  ULogTopic& topic = file_.topics[t];
  TopicState& state = state_[t];
  if (payload.size() - 2 != static_cast<size_t>(topic.message_size)) {
    Fail(pos, "data message of '" + topic.Label() + "' has " +
                  std::to_string(payload.size() - 2) + " bytes, its format " +
                  std::to_string(topic.message_size));
  }
  const size_t start = pos + kMessageHeaderSize + 2;
  const uint64_t timestamp = LoadUnsigned<uint64_t>(
      bytes_.data() + start + static_cast<size_t>(state.timestamp_offset));
  topic.timestamps_us.push_back(timestamp);
  if (state.decode) state.starts.push_back(start);
  // pyulog's last_timestamp: the largest non-zero data timestamp.
  if (timestamp != 0 && timestamp > file_.last_timestamp_us)
    file_.last_timestamp_us = timestamp;
}

void Parser::Logged(uint8_t type, size_t pos, std::string_view payload) {
  const size_t fixed = type == 'L' ? 9 : 11;
  if (payload.size() < fixed) {
    Fail(pos, std::string("logged string message ") + TypeName(type) + " has " +
                  std::to_string(payload.size()) + " bytes, fewer than " +
                  std::to_string(fixed));
  }
  ULogMessage m;
  m.level = static_cast<unsigned char>(payload[0]);
  m.tagged = type == 'C';
  if (m.tagged) m.tag = LoadUnsigned<uint16_t>(payload.data() + 1);
  m.timestamp_us = LoadUnsigned<uint64_t>(payload.data() + fixed - 8);
  m.text = std::string(payload.substr(fixed));
  file_.messages.push_back(std::move(m));
}

// Every field of every decoded topic as one column, in blocks of rows whose
// messages stay in the L1 cache while their fields are read.
void Parser::Decode() {
  constexpr size_t kBlock = 128;
  const char* base = bytes_.data();
  for (size_t t = 0; t < file_.topics.size(); ++t) {
    ULogTopic& topic = file_.topics[t];
    const TopicState& state = state_[t];
    if (!state.decode) continue;
    const size_t n = state.starts.size();
    topic.values.resize(topic.fields.size());
    for (auto& column : topic.values) column.resize(n);
    for (size_t b = 0; b < n; b += kBlock) {
      const size_t count = std::min(kBlock, n - b);
      for (size_t f = 0; f < topic.fields.size(); ++f) {
        DecodeRows(topic.fields[f].type, base, state.starts.data() + b, count,
                   static_cast<size_t>(topic.fields[f].offset),
                   topic.values[f].data() + b);
      }
    }
  }
}

}  // namespace flightid::io::internal
