#include "mien/timeline/timeline_json.h"

#include <array>
#include <cmath>
#include <iterator>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "mien/base/json_sax.h"

namespace mien {
namespace {

using nlohmann::json;

const char* SideJson(Side side) { return SideSuffix(side); }

// Rounds to 6 decimals so files are stable across platforms and diff well.
double Round6(double x) { return std::round(x * 1e6) / 1e6; }

// Reads members strictly so a malformed document names the member at fault.
class Reader {
 public:
  explicit Reader(std::string& error) : error_(error) {}

  bool Number(const json& object, const char* key, double& out, const std::string& where) {
    auto it = object.find(key);
    if (it == object.end() || !it->is_number()) return Fail(fmt::format("{}: '{}' must be a number", where, key));
    out = it->get<double>();
    if (!std::isfinite(out)) return Fail(fmt::format("{}: '{}' is not finite", where, key));
    return true;
  }
  bool Int(const json& object, const char* key, int& out, const std::string& where, int lo, int hi) {
    auto it = object.find(key);
    if (it == object.end() || !it->is_number_integer())
      return Fail(fmt::format("{}: '{}' must be an integer", where, key));
    long long v = it->get<long long>();
    if (v < lo || v > hi) return Fail(fmt::format("{}: '{}' = {} is outside [{}, {}]", where, key, v, lo, hi));
    out = static_cast<int>(v);
    return true;
  }
  bool String(const json& object, const char* key, std::string& out, const std::string& where, bool required) {
    auto it = object.find(key);
    if (it == object.end()) return required ? Fail(fmt::format("{}: '{}' is missing", where, key)) : true;
    if (!it->is_string()) return Fail(fmt::format("{}: '{}' must be a string", where, key));
    out = it->get<std::string>();
    return true;
  }
  bool Fail(std::string message) {
    error_ = std::move(message);
    return false;
  }

 private:
  std::string& error_;
};

bool ReadSide(Reader& reader, const json& object, Side& side, const std::string& where) {
  std::string s;
  if (!reader.String(object, "side", s, where, false)) return false;
  if (s.empty()) side = Side::None;
  else if (s == "L") side = Side::Left;
  else if (s == "R") side = Side::Right;
  else return reader.Fail(fmt::format("{}: 'side' must be \"L\", \"R\" or \"\"", where));
  return true;
}

// A timeline is at most 5 levels deep; deeper input would only cost stack later. The depth is the
// one json::parse's callback saw, which this reader used to bound it with.
constexpr JsonDomOptions kTimelineJson{/*max_depth=*/16};

// Writes JSON text straight into a string, in the layout of nlohmann's dump(1): the output is
// byte-identical to the DOM-based writer it replaces, so timelines on disk and golden files do not
// change. No JSON values are built: nlohmann's initializer-list constructor and its destructor
// allocate inside noexcept code, so running out of memory there ended in std::terminate instead of
// std::bad_alloc reaching the command line.
class JsonWriter {
 public:
  explicit JsonWriter(std::string& out) : out_(out) {}

  // Containers: members and elements are written by the caller in between.
  void BeginObject() { Open('{'); }
  void EndObject() { Close('}'); }
  void BeginArray() { Open('['); }
  void EndArray() { Close(']'); }
  // The key of the next member. Members must come in byte order of their keys (nlohmann's objects
  // are std::maps, so the old output was sorted).
  void Key(std::string_view key) {
    Element();
    String(key);
    out_ += ": ";
    after_key_ = true;
  }
  template <typename T>
  void Member(std::string_view key, const T& value) {
    Key(key);
    Value(value);
  }

  void Value(std::string_view s) {
    Element();
    String(s);
  }
  void Value(const char* s) { Value(std::string_view(s)); }
  void Value(const std::string& s) { Value(std::string_view(s)); }
  void Value(int v) {
    Element();
    fmt::format_to(std::back_inserter(out_), "{}", v);
  }
  void Value(double v) {
    Element();
    if (!std::isfinite(v)) {
      out_ += "null";  // What nlohmann writes for NaN and infinities.
      return;
    }
    // Most samples of a long timeline are a channel at rest: nlohmann writes +0 as "0.0", and
    // that needs no conversion.
    if (v == 0 && !std::signbit(v)) {
      out_ += "0.0";
      return;
    }
    // nlohmann's own Grisu2 conversion and layout ("1.0", "1e-07"), so every digit stays as before.
    std::array<char, 64> buffer;
    char* end = nlohmann::detail::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
    out_.append(buffer.data(), static_cast<size_t>(end - buffer.data()));
  }

 private:
  struct Level {
    bool empty = true;
  };

  void Open(char bracket) {
    Element();
    out_ += bracket;
    levels_.push_back(Level{});
  }
  void Close(char bracket) {
    bool empty = levels_.back().empty;
    levels_.pop_back();
    if (!empty) {
      out_ += '\n';
      Indent();
    }
    out_ += bracket;
  }
  // Before a key, or a value that is not a member's: separator, new line, indentation.
  void Element() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (levels_.empty()) return;
    out_ += levels_.back().empty ? "\n" : ",\n";
    levels_.back().empty = false;
    Indent();
  }
  void Indent() { out_.append(levels_.size(), ' '); }

  // nlohmann's escaping without ensure_ascii: the two-character escapes, \u00XX for the other
  // control characters, everything else as is. Invalid UTF-8 (only a file name can hold it) is
  // replaced by U+FFFD, where nlohmann threw type_error 316.
  void String(std::string_view s) {
    out_ += '"';
    size_t i = 0;
    while (i < s.size()) {
      unsigned char c = static_cast<unsigned char>(s[i]);
      if (c >= 0x80) {
        size_t n = Utf8Length(s, i);
        if (n == 0) {
          out_ += "\xEF\xBF\xBD";
          ++i;
        } else {
          out_.append(s.data() + i, n);
          i += n;
        }
        continue;
      }
      switch (c) {
        case '\b': out_ += "\\b"; break;
        case '\t': out_ += "\\t"; break;
        case '\n': out_ += "\\n"; break;
        case '\f': out_ += "\\f"; break;
        case '\r': out_ += "\\r"; break;
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        default:
          if (c < 0x20) fmt::format_to(std::back_inserter(out_), "\\u{:04x}", c);
          else out_ += static_cast<char>(c);
      }
      ++i;
    }
    out_ += '"';
  }

  // Length of the well-formed UTF-8 sequence starting at s[i] (a byte >= 0x80), 0 if ill-formed.
  static size_t Utf8Length(std::string_view s, size_t i) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    auto byte = [&](size_t k) { return static_cast<unsigned char>(s[i + k]); };
    // The second byte's range excludes overlong forms, surrogates and code points above U+10FFFF.
    unsigned char lo = c == 0xE0 ? 0xA0 : c == 0xF0 ? 0x90 : 0x80;
    unsigned char hi = c == 0xED ? 0x9F : c == 0xF4 ? 0x8F : 0xBF;
    if (byte(1) < lo || byte(1) > hi) return 0;
    for (size_t k = 2; k < n; ++k)
      if (byte(k) < 0x80 || byte(k) > 0xBF) return 0;
    return n;
  }

  std::string& out_;
  std::vector<Level> levels_;
  bool after_key_ = false;
};

}  // namespace

std::string TimelineToJson(const Timeline& timeline, bool with_samples) {
  std::string out;
  std::vector<double> scratch;  // One unsampled channel's values at a time.
  // The document holds the duration to the microsecond, and a reader counts the frames from that:
  // write as many samples as it will expect. Rounding can move a duration across a frame boundary
  // (3.2999996 s at 30 fps: 99 frames in memory, 100 in the file), found by the compile fuzzer.
  Timeline stored_shape;
  stored_shape.fps = timeline.fps;
  stored_shape.duration = Round6(timeline.duration);
  const int frames = stored_shape.frame_count();
  JsonWriter w(out);
  w.BeginObject();
  w.Member("blend", BlendName(timeline.blend));
  w.Member("duration", stored_shape.duration);
  w.Member("easing", "smoothstep");
  w.Member("format", "mien-timeline");
  w.Member("fps", timeline.fps);
  w.Member("frames", frames);
  w.Member("source", timeline.source);
  if (!timeline.timing.empty()) w.Member("timing", timeline.timing);
  w.Key("tracks");
  w.BeginArray();
  for (const Track& track : timeline.tracks) {
    w.BeginObject();
    auto write_channel = [&](const Channel& c) {
      w.BeginObject();
      w.Member("au", c.au);
      w.Key("curves");
      w.BeginArray();
      for (const Curve& curve : c.curves) {
        w.BeginObject();
        w.Member("instance", curve.instance);
        w.Key("keys");
        w.BeginArray();
        for (const Key& k : curve.keys) {
          w.BeginArray();
          w.Value(Round6(k.time));
          w.Value(Round6(k.value));
          w.EndArray();
        }
        w.EndArray();
        w.EndObject();
      }
      w.EndArray();
      w.Member("name", c.Name());
      if (with_samples) {
        w.Key("samples");
        w.BeginArray();
        const std::vector<double>& values = SampledValues(timeline, c, scratch);
        for (int i = 0; i < frames; ++i) {
          const size_t k = static_cast<size_t>(i);
          w.Value(Round6(k < values.size() ? values[k] : EvaluateChannel(c, i / timeline.fps, timeline.blend)));
        }
        w.EndArray();
      }
      w.Member("side", SideJson(c.side));
      w.EndObject();
    };
    w.Key("channels");
    w.BeginArray();
    for (const Channel& c : track.channels) write_channel(c);
    w.EndArray();
    w.Key("instances");
    w.BeginArray();
    for (const InstanceRecord& r : track.instances) {
      w.BeginObject();
      w.Member("attackPeak", Round6(r.attack_peak));
      w.Key("aus");
      w.BeginArray();
      for (const auto& a : r.aus) {
        w.BeginObject();
        w.Member("au", a.au);
        w.Member("intensity", Round6(a.intensity));
        w.Member("side", SideJson(a.side));
        w.EndObject();
      }
      w.EndArray();
      w.Member("column", r.column);
      w.Member("emblem", r.emblem);
      w.Member("end", Round6(r.end));
      w.Member("expression", r.expression);
      w.Member("intensity", Round6(r.intensity));
      w.Member("line", r.line);
      w.Member("relax", Round6(r.relax));
      w.Member("start", Round6(r.start));
      w.EndObject();
    }
    w.EndArray();
    w.Member("speaker", track.speaker);
    // Version 2: the speech channels, kept apart from the expression channels (docs/visemes.md).
    w.Key("speech");
    w.BeginArray();
    for (const Channel& c : track.speech) write_channel(c);
    w.EndArray();
    w.Key("visemes");
    w.BeginArray();
    for (const VisemeCurve& v : track.visemes) {
      w.BeginObject();
      w.Key("keys");
      w.BeginArray();
      for (const Key& k : v.keys) {
        w.BeginArray();
        w.Value(Round6(k.time));
        w.Value(Round6(k.value));
        w.EndArray();
      }
      w.EndArray();
      w.Member("viseme", v.viseme);
      w.EndObject();
    }
    w.EndArray();
    w.Key("words");
    w.BeginArray();
    for (const TimedWord& word : track.words) {
      w.BeginObject();
      w.Member("end", Round6(word.end));
      w.Member("start", Round6(word.start));
      w.Member("text", word.text);
      w.EndObject();
    }
    w.EndArray();
    w.EndObject();
  }
  w.EndArray();
  w.Member("version", Timeline::kFormatVersion);
  w.EndObject();
  out += '\n';
  return out;
}

bool TimelineFromJson(const std::string& text, Timeline& timeline, std::string& error) {
  JsonDom dom;
  JsonDomError dom_error;
  if (!ParseJsonDom(text, kTimelineJson, dom.root(), dom_error)) {
    bool depth = dom_error.kind == JsonDomError::Kind::Depth;
    error = (depth ? "not a timeline: " : "not valid JSON: ") + dom_error.message;
    return false;
  }
  const json& doc = dom.root();
  Reader reader(error);
  if (!doc.is_object()) return reader.Fail("the document must be a JSON object");
  std::string format;
  if (!reader.String(doc, "format", format, "timeline", true)) return false;
  if (format != "mien-timeline")
    return reader.Fail(fmt::format("timeline: 'format' is \"{}\", not \"mien-timeline\"", format));
  int version = 0;
  if (!reader.Int(doc, "version", version, "timeline", 1, 1000)) return false;
  if (version > Timeline::kFormatVersion)
    return reader.Fail(
        fmt::format("timeline: version {} is newer than this mien reads ({})", version, Timeline::kFormatVersion));
  timeline = Timeline{};
  if (!reader.String(doc, "source", timeline.source, "timeline", false)) return false;
  if (!reader.String(doc, "timing", timeline.timing, "timeline", false)) return false;
  if (!reader.Number(doc, "fps", timeline.fps, "timeline")) return false;
  if (!(timeline.fps > 0 && timeline.fps <= 1000)) return reader.Fail("timeline: 'fps' must be in (0, 1000]");
  if (!reader.Number(doc, "duration", timeline.duration, "timeline")) return false;
  if (!(timeline.duration >= 0 && timeline.duration <= 24 * 3600))
    return reader.Fail("timeline: 'duration' must be in [0, 86400] seconds");
  std::string blend = "max";
  if (!reader.String(doc, "blend", blend, "timeline", false)) return false;
  if (blend != "max" && blend != "sum") return reader.Fail("timeline: 'blend' must be \"max\" or \"sum\"");
  timeline.blend = blend == "max" ? Blend::Max : Blend::Sum;
  auto tracks = doc.find("tracks");
  if (tracks == doc.end() || !tracks->is_array()) return reader.Fail("timeline: 'tracks' must be an array");
  const int frames = timeline.frame_count();
  // Samples are materialised per channel: bound frames x channels (as TimelineBoundsProblem does,
  // counted from the document) before allocating any.
  // A channel without "samples" is sampled here from its curves: a 100-byte document naming one
  // channel for 12 hours at 1000 fps would make 43 M samples (350 MB, and 13 GB of OpenFace CSV)
  // out of nothing (libFuzzer). The samples it makes are bounded by the document's own size.
  size_t channel_count = 0, computed_channels = 0;
  for (const json& t : *tracks) {
    for (const char* key : {"channels", "speech", "visemes"}) {
      auto c = t.find(key);
      if (!t.is_object() || c == t.end() || !c->is_array()) continue;
      channel_count += c->size();
      if (std::string_view(key) != "visemes")  // Viseme curves stay keys.
        for (const json& channel : *c) computed_channels += channel.is_object() && !channel.contains("samples");
    }
  }
  if (std::string problem = SampleCountProblem(frames, static_cast<double>(channel_count)); !problem.empty())
    return reader.Fail("timeline: " + problem);
  const double computed_limit = ComputedSampleLimit(text.size());
  if (static_cast<double>(frames) * static_cast<double>(computed_channels) > computed_limit)
    return reader.Fail(fmt::format(
        "timeline: {} frames x {} channels without 'samples' is more than the {} samples a document of {} bytes "
        "may leave to be computed (2^18 + 4 per byte); write their samples",
        frames, computed_channels, static_cast<long long>(computed_limit), text.size()));
  for (size_t ti = 0; ti < tracks->size(); ++ti) {
    const json& t = (*tracks)[ti];
    std::string where = fmt::format("tracks[{}]", ti);
    if (!t.is_object()) return reader.Fail(where + " must be an object");
    Track track;
    if (!reader.String(t, "speaker", track.speaker, where, false)) return false;
    if (auto words = t.find("words"); words != t.end() && words->is_array()) {
      for (size_t wi = 0; wi < words->size(); ++wi) {
        const json& w = (*words)[wi];
        std::string wwhere = fmt::format("{}.words[{}]", where, wi);
        if (!w.is_object()) return reader.Fail(wwhere + " must be an object");
        TimedWord word;
        if (!reader.String(w, "text", word.text, wwhere, true) || !reader.Number(w, "start", word.start, wwhere) ||
            !reader.Number(w, "end", word.end, wwhere))
          return false;
        track.words.push_back(std::move(word));
      }
    }
    if (auto instances = t.find("instances"); instances != t.end() && instances->is_array()) {
      for (size_t ii = 0; ii < instances->size(); ++ii) {
        const json& r = (*instances)[ii];
        std::string iwhere = fmt::format("{}.instances[{}]", where, ii);
        if (!r.is_object()) return reader.Fail(iwhere + " must be an object");
        InstanceRecord rec;
        if (!reader.String(r, "expression", rec.expression, iwhere, true) ||
            !reader.String(r, "emblem", rec.emblem, iwhere, false) || !reader.Number(r, "start", rec.start, iwhere) ||
            !reader.Number(r, "attackPeak", rec.attack_peak, iwhere) || !reader.Number(r, "relax", rec.relax, iwhere) ||
            !reader.Number(r, "end", rec.end, iwhere) || !reader.Number(r, "intensity", rec.intensity, iwhere))
          return false;
        if (r.contains("line") && !reader.Int(r, "line", rec.line, iwhere, 0, 1 << 30)) return false;
        if (r.contains("column") && !reader.Int(r, "column", rec.column, iwhere, 0, 1 << 30)) return false;
        if (auto aus = r.find("aus"); aus != r.end() && aus->is_array()) {
          for (size_t ai = 0; ai < aus->size(); ++ai) {
            const json& a = (*aus)[ai];
            std::string awhere = fmt::format("{}.aus[{}]", iwhere, ai);
            if (!a.is_object()) return reader.Fail(awhere + " must be an object");
            InstanceRecord::AuActivation act;
            if (!reader.Int(a, "au", act.au, awhere, 1, 99) || !ReadSide(reader, a, act.side, awhere) ||
                !reader.Number(a, "intensity", act.intensity, awhere))
              return false;
            rec.aus.push_back(act);
          }
        }
        track.instances.push_back(std::move(rec));
      }
    }
    // A curve's keys, expression or viseme: [time, value] pairs, value in [0, 1], times in order.
    auto read_keys = [&](const json& owner, const std::string& owner_where, std::vector<Key>& into) {
      auto keys = owner.find("keys");
      if (keys == owner.end() || !keys->is_array()) return reader.Fail(owner_where + ": 'keys' must be an array");
      double last_time = -INFINITY;
      for (size_t ki = 0; ki < keys->size(); ++ki) {
        const json& k = (*keys)[ki];
        if (!k.is_array() || k.size() != 2 || !k[0].is_number() || !k[1].is_number())
          return reader.Fail(fmt::format("{}.keys[{}] must be [time, value]", owner_where, ki));
        Key key{k[0].get<double>(), k[1].get<double>()};
        if (!std::isfinite(key.time) || !std::isfinite(key.value) || key.value < 0 || key.value > 1)
          return reader.Fail(fmt::format("{}.keys[{}]: value must be finite and in [0, 1]", owner_where, ki));
        if (key.time < last_time)
          return reader.Fail(fmt::format("{}.keys[{}]: times must not decrease", owner_where, ki));
        last_time = key.time;
        into.push_back(key);
      }
      return true;
    };
    // The expression channels, and (version 2) the speech channels, in one form.
    auto read_channels = [&](const char* key, std::vector<Channel>& into) {
      auto channels = t.find(key);
      if (channels == t.end() || !channels->is_array())
        return reader.Fail(fmt::format("{}: '{}' must be an array", where, key));
      for (size_t ci = 0; ci < channels->size(); ++ci) {
        const json& c = (*channels)[ci];
        std::string cwhere = fmt::format("{}.{}[{}]", where, key, ci);
        if (!c.is_object()) return reader.Fail(cwhere + " must be an object");
        Channel channel;
        if (!reader.Int(c, "au", channel.au, cwhere, 1, 99) || !ReadSide(reader, c, channel.side, cwhere)) return false;
        auto curves = c.find("curves");
        if (curves == c.end() || !curves->is_array()) return reader.Fail(cwhere + ": 'curves' must be an array");
        for (size_t vi = 0; vi < curves->size(); ++vi) {
          const json& cv = (*curves)[vi];
          std::string vwhere = fmt::format("{}.curves[{}]", cwhere, vi);
          if (!cv.is_object()) return reader.Fail(vwhere + " must be an object");
          Curve curve;
          if (cv.contains("instance") && !reader.Int(cv, "instance", curve.instance, vwhere, -1, 1 << 30)) return false;
          if (!read_keys(cv, vwhere, curve.keys)) return false;
          channel.curves.push_back(std::move(curve));
        }
        if (auto samples = c.find("samples"); samples != c.end()) {
          if (!samples->is_array() || static_cast<int>(samples->size()) != frames)
            return reader.Fail(
                fmt::format("{}: 'samples' must be an array of {} numbers (duration x fps + 1)", cwhere, frames));
          channel.samples.reserve(samples->size());
          for (size_t si = 0; si < samples->size(); ++si) {
            const json& s = (*samples)[si];
            double v = s.is_number() ? s.get<double>() : NAN;
            if (!std::isfinite(v) || v < 0 || v > 1)
              return reader.Fail(fmt::format("{}.samples[{}] must be a number in [0, 1]", cwhere, si));
            channel.samples.push_back(v);
          }
        } else {
          channel.samples.resize(static_cast<size_t>(frames));
          for (int i = 0; i < frames; ++i)
            channel.samples[static_cast<size_t>(i)] = EvaluateChannel(channel, i / timeline.fps, timeline.blend);
        }
        into.push_back(std::move(channel));
      }
      return true;
    };
    if (!read_channels("channels", track.channels)) return false;
    if (version >= 2) {
      if (!read_channels("speech", track.speech)) return false;
      for (const Channel& c : track.speech)
        if (c.side != Side::None) return reader.Fail(where + ": speech channels have no side");
      auto visemes = t.find("visemes");
      if (visemes == t.end() || !visemes->is_array()) return reader.Fail(where + ": 'visemes' must be an array");
      for (size_t vi = 0; vi < visemes->size(); ++vi) {
        const json& v = (*visemes)[vi];
        std::string vwhere = fmt::format("{}.visemes[{}]", where, vi);
        if (!v.is_object()) return reader.Fail(vwhere + " must be an object");
        VisemeCurve curve;
        if (!reader.String(v, "viseme", curve.viseme, vwhere, true)) return false;
        if (!read_keys(v, vwhere, curve.keys)) return false;
        track.visemes.push_back(std::move(curve));
      }
    }
    timeline.tracks.push_back(std::move(track));
  }
  return true;
}

std::string TimelineToCsv(const Timeline& timeline) {
  std::string out = "time";
  const bool prefix = timeline.tracks.size() > 1;
  for (const Track& track : timeline.tracks) {
    for (const Channel& c : track.channels) {
      out += ',';
      if (prefix) out += track.speaker + ".";
      out += c.Name();
    }
  }
  out += '\n';
  // A row per frame needs every channel's values at once: sample the unsampled ones up front.
  size_t channel_count = 0;
  for (const Track& track : timeline.tracks) channel_count += track.channels.size();
  std::vector<std::vector<double>> scratch;
  scratch.reserve(channel_count);  // The columns point into it: no reallocation.
  std::vector<const std::vector<double>*> columns;
  for (const Track& track : timeline.tracks)
    for (const Channel& c : track.channels) {
      scratch.emplace_back();
      columns.push_back(&SampledValues(timeline, c, scratch.back()));
    }
  const int frames = timeline.frame_count();
  for (int i = 0; i < frames; ++i) {
    out += fmt::format("{:.6f}", i / timeline.fps);
    for (const std::vector<double>* column : columns) out += fmt::format(",{:.6f}", (*column)[static_cast<size_t>(i)]);
    out += '\n';
  }
  return out;
}

}  // namespace mien
