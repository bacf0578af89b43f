// pack_head: ICT-FaceKit OBJ files -> the project's packed head asset (runtime/head/README.md).
//
//   pack_head ICT_DIR OUT_FILE
//
// reads ICT_DIR/generic_neutral_mesh.obj and every ICT_DIR/expressions/*.obj or *.obj.gz (sorted
// by file name), keeps each shape's vertices that move more than 0.05 mm (0.005 cm), and writes
// the asset. The output depends only on the input bytes: no time stamps, no paths, fixed order.
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mien/runtime/head.h"

namespace {

using mien::runtime::FloatToHalf;
using mien::runtime::HalfToFloat;

// Threshold on |shape - neutral| in model units (cm): 0.05 mm, above ICT's ~0.01 mm noise.
constexpr double kMoveThreshold = 0.005;

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "pack_head: %s\n", message.c_str());
  std::exit(1);
}

// Whole file, gunzipped when the name ends in ".gz".
std::string ReadAll(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");  // Reads plain files unchanged too.
  if (!f) Die("cannot open " + path);
  std::string out;
  char buffer[1 << 16];
  int n;
  while ((n = gzread(f, buffer, sizeof buffer)) > 0) out.append(buffer, static_cast<size_t>(n));
  if (n < 0) Die("cannot read " + path);
  gzclose(f);
  return out;
}

struct Obj {
  std::vector<double> v;   // 3 per vertex.
  std::vector<double> vt;  // 2 per texture coordinate.
  std::vector<int> face_sizes;
  std::vector<int> corner_v, corner_vt;  // 0-based.
};

// The OBJ subset ICT uses: "v x y z", "vt u v", "f v/vt[/vn] ..." with positive 1-based indices.
Obj ParseObj(const std::string& path, const std::string& text) {
  Obj obj;
  size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string s = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    auto fail = [&](const char* what) { Die(path + ":" + std::to_string(line) + ": " + what); };
    const char* p = s.c_str();
    char* q = nullptr;
    if (s.rfind("v ", 0) == 0) {
      p += 2;
      for (int k = 0; k < 3; ++k) {
        double x = std::strtod(p, &q);
        if (q == p || !std::isfinite(x)) fail("bad vertex coordinate");
        obj.v.push_back(x);
        p = q;
      }
    } else if (s.rfind("vt ", 0) == 0) {
      p += 3;
      for (int k = 0; k < 2; ++k) {
        double x = std::strtod(p, &q);
        if (q == p || !std::isfinite(x)) fail("bad texture coordinate");
        obj.vt.push_back(x);
        p = q;
      }
    } else if (s.rfind("f ", 0) == 0) {
      p += 2;
      int count = 0;
      while (true) {
        while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
        if (!*p) break;
        long a = std::strtol(p, &q, 10);
        if (q == p || a < 1) fail("bad face index");
        p = q;
        long b = 0;
        if (*p == '/') {
          ++p;
          b = std::strtol(p, &q, 10);
          if (q == p || b < 1) fail("face corner without a texture index");
          p = q;
          if (*p == '/') {
            ++p;
            std::strtol(p, &q, 10);
            p = q;
          }
        } else {
          fail("face corner without a texture index");
        }
        obj.corner_v.push_back(static_cast<int>(a - 1));
        obj.corner_vt.push_back(static_cast<int>(b - 1));
        ++count;
      }
      if (count < 3 || count > 255) fail("face with fewer than 3 or more than 255 corners");
      obj.face_sizes.push_back(count);
    }
  }
  const size_t nv = obj.v.size() / 3, nt = obj.vt.size() / 2;
  for (size_t i = 0; i < obj.corner_v.size(); ++i)
    if (static_cast<size_t>(obj.corner_v[i]) >= nv || static_cast<size_t>(obj.corner_vt[i]) >= nt)
      Die(path + ": face index out of range");
  return obj;
}

void PutU32(std::string& out, uint32_t x) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((x >> (8 * k)) & 0xff));
}
void PutU16(std::string& out, uint32_t x) {
  out.push_back(static_cast<char>(x & 0xff));
  out.push_back(static_cast<char>((x >> 8) & 0xff));
}
void PutF32(std::string& out, float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, 4);
  PutU32(out, bits);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: pack_head ICT_DIR OUT_FILE\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = argv[1];
  const Obj neutral =
      ParseObj((dir / "generic_neutral_mesh.obj").string(), ReadAll((dir / "generic_neutral_mesh.obj").string()));
  const size_t V = neutral.v.size() / 3, T = neutral.vt.size() / 2, F = neutral.face_sizes.size(),
               C = neutral.corner_v.size();
  if (V == 0 || V > mien::runtime::kHeadMaxVertices) Die("neutral mesh: bad vertex count");

  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir / "expressions")) {
    const std::string name = entry.path().filename().string();
    auto ends = [&](const std::string& tail) {
      return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (ends(".obj") || ends(".obj.gz")) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });
  if (files.empty() || files.size() > mien::runtime::kHeadMaxShapes) Die("expressions/: no shapes or too many");

  struct Packed {
    std::string name;
    std::vector<uint32_t> indices;
    std::vector<uint16_t> deltas;
  };
  std::vector<Packed> shapes;
  double worst_relative = 0;
  size_t total = 0;
  for (const fs::path& file : files) {
    std::string name = file.filename().string();
    name = name.substr(0, name.find('.'));
    if (name.empty() || name.size() > mien::runtime::kHeadMaxNameBytes) Die("bad shape name " + name);
    const Obj shape = ParseObj(file.string(), ReadAll(file.string()));
    if (shape.v.size() != neutral.v.size() || shape.corner_v != neutral.corner_v ||
        shape.face_sizes != neutral.face_sizes)
      Die(file.string() + ": topology differs from the neutral mesh");
    Packed packed;
    packed.name = name;
    for (size_t i = 0; i < V; ++i) {
      double d[3], length = 0;
      for (int k = 0; k < 3; ++k) {
        d[k] = shape.v[3 * i + k] - neutral.v[3 * i + k];
        length += d[k] * d[k];
      }
      length = std::sqrt(length);
      if (!(length > kMoveThreshold)) continue;
      packed.indices.push_back(static_cast<uint32_t>(i));
      double err = 0;
      for (int k = 0; k < 3; ++k) {
        uint16_t h = FloatToHalf(static_cast<float>(d[k]));
        packed.deltas.push_back(h);
        double e = HalfToFloat(h) - d[k];
        err += e * e;
      }
      worst_relative = std::max(worst_relative, std::sqrt(err) / length);
    }
    total += packed.indices.size();
    shapes.push_back(std::move(packed));
  }

  const bool narrow = V <= 65536 && T <= 65536;
  const uint32_t width = narrow ? 2 : 4;
  size_t name_bytes = 0;
  for (const Packed& s : shapes) name_bytes += s.name.size();

  std::string out;
  out.append(mien::runtime::kHeadMagic, 8);
  PutU32(out, mien::runtime::kHeadFormatVersion);
  PutU32(out, static_cast<uint32_t>(V));
  PutU32(out, static_cast<uint32_t>(T));
  PutU32(out, static_cast<uint32_t>(F));
  PutU32(out, static_cast<uint32_t>(C));
  PutU32(out, static_cast<uint32_t>(shapes.size()));
  PutU32(out, static_cast<uint32_t>(total));
  PutU32(out, static_cast<uint32_t>(name_bytes));
  PutU32(out, width);
  PutF32(out, 10.0f);  // mm per unit: ICT is in cm.
  for (const Packed& s : shapes) {
    PutU32(out, static_cast<uint32_t>(s.indices.size()));
    PutU32(out, static_cast<uint32_t>(s.name.size()));
  }
  for (const Packed& s : shapes) out += s.name;
  for (double x : neutral.v) PutF32(out, static_cast<float>(x));
  for (double x : neutral.vt) PutF32(out, static_cast<float>(x));
  for (int n : neutral.face_sizes) out.push_back(static_cast<char>(n));
  auto put_index = [&](uint32_t x) { narrow ? PutU16(out, x) : PutU32(out, x); };
  for (int i : neutral.corner_v) put_index(static_cast<uint32_t>(i));
  for (int i : neutral.corner_vt) put_index(static_cast<uint32_t>(i));
  for (const Packed& s : shapes)
    for (uint32_t i : s.indices) put_index(i);
  for (const Packed& s : shapes)
    for (uint16_t h : s.deltas) PutU16(out, h);
  PutU32(out, mien::runtime::Crc32(out.data(), out.size()));
  const size_t unpacked_size = out.size();
  out = mien::runtime::PackHeadBytes(out);

  std::ofstream file(argv[2], std::ios::binary | std::ios::trunc);
  if (!file || !file.write(out.data(), static_cast<std::streamsize>(out.size())) || !file.flush())
    Die(std::string("cannot write ") + argv[2]);
  std::printf(
      "pack_head: %zu vertices, %zu faces, %zu shapes, %zu moving vertex entries, %zu bytes packed from %zu; "
      "worst float16 error %.3g of the delta length\n",
      V, F, shapes.size(), total, out.size(), unpacked_size, worst_relative);
  return 0;
}
