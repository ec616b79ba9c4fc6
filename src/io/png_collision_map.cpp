#include "multiarm/io/png_collision_map.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>

#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"

namespace multiarm::io {

namespace {

void putU32(std::string& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<char>((v >> s) & 0xffu));
}

void pngChunk(std::string& out, const char* type, const std::string& data) {
  putU32(out, static_cast<std::uint32_t>(data.size()));
  std::string body(type, 4);
  body += data;
  out += body;
  putU32(out, static_cast<std::uint32_t>(
                  crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

std::string encodePng(int width, int height, const std::vector<std::uint8_t>& rgb, const std::string& path) {
  std::string raw;
  raw.reserve(static_cast<std::size_t>(height) * (3 * width + 1));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);  // filter: none
    raw.append(reinterpret_cast<const char*>(rgb.data()) + static_cast<std::size_t>(y) * 3 * width,
               static_cast<std::size_t>(3 * width));
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), 6) != Z_OK)
    throw Error("collision map image " + path + ": zlib compression failed");
  z.resize(size);
  std::string out("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  putU32(ihdr, static_cast<std::uint32_t>(width));
  putU32(ihdr, static_cast<std::uint32_t>(height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bit, RGB, deflate, no filter, no interlace
  pngChunk(out, "IHDR", ihdr);
  pngChunk(out, "IDAT", z);
  pngChunk(out, "IEND", "");
  return out;
}

}  // namespace

std::string collisionMapImage(const planning::time_adjustment::CollisionMap& map, const std::string& path,
                              const std::vector<planning::time_adjustment::MapCurve>& curves, int pixels_per_cell) {
  auto endsWith = [&](const char* ext) {
    const std::string e(ext);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  enum class Format { Png, Ppm, Pgm } format;
  if (endsWith(".png"))
    format = Format::Png;
  else if (endsWith(".ppm"))
    format = Format::Ppm;
  else if (endsWith(".pgm"))
    format = Format::Pgm;
  else
    throw Error("collision map image " + path + ": the file name must end in .png, .ppm or .pgm");
  if (pixels_per_cell < 1 || pixels_per_cell > 64)
    throw Error("collision map image " + path + ": pixels_per_cell must be in 1..64, got " +
                std::to_string(pixels_per_cell));

  const int n = map.resolution();
  const int w = n * pixels_per_cell, hgt = w;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * hgt * 3, 255);
  auto set = [&](int x, int y_up, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y_up < 0 || x >= w || y_up >= hgt) return;
    const std::size_t o = (static_cast<std::size_t>(hgt - 1 - y_up) * w + x) * 3;
    rgb[o] = c[0];
    rgb[o + 1] = c[1];
    rgb[o + 2] = c[2];
  };
  const std::array<std::uint8_t, 3> dark{40, 40, 40}, border{215, 215, 215}, red{220, 20, 20};
  for (const planning::time_adjustment::MapCell& c : map.leaves()) {
    const int x0 = c.i * pixels_per_cell, y0 = c.j * pixels_per_cell, s = c.size * pixels_per_cell;
    for (int y = y0; y < y0 + s; ++y)
      for (int x = x0; x < x0 + s; ++x) {
        const bool edge = (x == x0 || y == y0) && s >= 4;
        if (!c.free)
          set(x, y, dark);
        else if (edge)
          set(x, y, border);
      }
  }
  for (const planning::time_adjustment::MapCurve& curve : curves) {
    const std::size_t m = std::min(curve.s1.size(), curve.s2.size());
    for (std::size_t k = 0; k + 1 < m; ++k) {
      const double x0 = curve.s1[k] * w, y0 = curve.s2[k] * hgt, x1 = curve.s1[k + 1] * w, y1 = curve.s2[k + 1] * hgt;
      const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
      for (int q = 0; q <= steps; ++q) {
        const double f = static_cast<double>(q) / steps;
        const int x = static_cast<int>(x0 + f * (x1 - x0)), y = static_cast<int>(y0 + f * (y1 - y0));
        for (int dy = -1; dy <= 0; ++dy)
          for (int dx = -1; dx <= 0; ++dx) set(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, hgt - 1), red);
      }
    }
  }

  std::string bytes;
  if (format == Format::Png) {
    bytes = encodePng(w, hgt, rgb, path);
  } else if (format == Format::Ppm) {
    bytes = "P6\n" + std::to_string(w) + " " + std::to_string(hgt) + "\n255\n";
    bytes.append(reinterpret_cast<const char*>(rgb.data()), rgb.size());
  } else {
    bytes = "P5\n" + std::to_string(w) + " " + std::to_string(hgt) + "\n255\n";
    for (std::size_t p = 0; p < rgb.size(); p += 3) {
      // Curves (red) become mid grey so they stay visible on both white and dark.
      const bool curve = rgb[p] == red[0] && rgb[p + 1] == red[1];
      bytes.push_back(static_cast<char>(curve ? 128 : rgb[p + 1]));
    }
  }
  return bytes;
}

void writeCollisionMapImage(const planning::time_adjustment::CollisionMap& map, const std::string& path,
                            const std::vector<planning::time_adjustment::MapCurve>& curves, int pixels_per_cell) {
  writeFileAtomically(path, collisionMapImage(map, path, curves, pixels_per_cell));
}

std::string stepImage(const planning::time_adjustment::CoordinationStep& step, const std::string& path,
                      int pixels_per_cell) {
  if (!step.map) throw Error("collision map image " + path + ": the step has no map");
  std::vector<planning::time_adjustment::MapCurve> curves;
  if (step.chosen.found) curves.push_back(step.chosen.curve(step.axis1, step.axis2));
  return collisionMapImage(*step.map, path, curves, pixels_per_cell);
}

void writeStepImage(const planning::time_adjustment::CoordinationStep& step, const std::string& path,
                    int pixels_per_cell) {
  writeFileAtomically(path, stepImage(step, path, pixels_per_cell));
}

}  // namespace multiarm::io
