// STL, binary or ASCII. A file is binary when its size is exactly 84 + 50 * (the triangle count at byte 80), or when
// it does not start with the text "solid"; every other file is ASCII. STL stores each triangle's corners separately:
// corners with exactly equal coordinates become one vertex (so that the triangles connect), in the order first met.
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>

#include "io/format_readers.h"

namespace genusmap::io {
namespace {

struct PointKey {
  double x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct PointHash {
  std::size_t operator()(const PointKey& p) const {
    std::uint64_t h = 1469598103934665603ull;
    for (double d : {p.x, p.y, p.z}) {
      if (d == 0.0) d = 0.0;  // -0 and +0 are the same point
      std::uint64_t bits = 0;
      std::memcpy(&bits, &d, sizeof(bits));
      h = (h ^ bits) * 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};

// Welds the corners of the triangles into shared vertices as they come.
class Welder {
 public:
  explicit Welder(std::size_t expected_corners) { index_.reserve(expected_corners / 4); }
  void add_corner(double x, double y, double z) {
    const auto [it, inserted] = index_.try_emplace(PointKey{x, y, z}, static_cast<int>(out.vertex_count()));
    if (inserted) out.coordinates.insert(out.coordinates.end(), {x, y, z});
    out.loop_vertices.push_back(it->second);
  }
  void end_triangle() { out.polygon_sizes.push_back(3); }
  PolygonLists out;

 private:
  std::unordered_map<PointKey, int, PointHash> index_;
};

std::uint32_t load_u32_le(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
         static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
}

float load_f32_le(const char* p) {
  const std::uint32_t bits = load_u32_le(p);
  float f = 0.0f;
  std::memcpy(&f, &bits, sizeof(f));
  return f;
}

// `token` equals the lower-case `keyword` in any case.
bool keyword_is(std::string_view token, std::string_view keyword) {
  if (token.size() != keyword.size()) return false;
  for (std::size_t k = 0; k < token.size(); ++k)
    if (std::tolower(static_cast<unsigned char>(token[k])) != keyword[k]) return false;
  return true;
}

// The first bytes look like an ASCII STL: "solid" in any case (after blanks), and no bytes a text file does not hold.
bool looks_ascii(std::string_view bytes) {
  const std::size_t start = bytes.find_first_not_of(" \t\r\n");
  if (start == std::string_view::npos) return false;
  Tokens first(bytes.substr(start, 6));
  std::string_view keyword;
  if (!first.next(keyword) || !keyword_is(keyword.substr(0, 5), "solid")) return false;
  const std::string_view head = bytes.substr(0, 512);
  for (char c : head) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') return false;
  }
  return true;
}

PolygonLists read_binary(const std::string& path, std::string_view bytes) {
  const std::size_t size = bytes.size();
  if (size < 84)
    refuse(path, "a binary STL needs 84 bytes for its header and triangle count; the file has " + std::to_string(size));
  const std::uint64_t declared = load_u32_le(bytes.data() + 80);
  const std::uint64_t needed = 84 + 50 * declared;
  const std::string says = "the binary STL header declares " + std::to_string(declared) + " triangles (" +
                           std::to_string(needed) + " bytes) but the file has " + std::to_string(size) + " bytes";
  if (declared == 0)
    refuse(path, "the binary STL header declares 0 triangles (the file has " + std::to_string(size) + " bytes)");
  if (needed != size) {
    const std::uint64_t body = size - 84;
    if (declared == 0xffffffffu)
      refuse(path, says + ": 4294967295, the largest count there is, marks a corrupt or unfinished file");
    if (needed > size && body % 50 == 0)
      refuse(path, says + ": it holds only " + std::to_string(body / 50) + " triangles (truncated?)");
    if (needed > size) refuse(path, says + ": it ends inside triangle " + std::to_string(body / 50) + " (truncated?)");
    if (body % 50 == 0)
      refuse(path, says + ": it holds " + std::to_string(body / 50) + " triangles, more than declared");
    refuse(path, says + ": " + std::to_string(size - needed) + " bytes follow the last triangle");
  }
  Welder welder(3 * declared);
  welder.out.loop_vertices.reserve(3 * declared);
  welder.out.polygon_sizes.reserve(declared);
  for (std::uint64_t t = 0; t < declared; ++t) {
    const char* triangle = bytes.data() + 84 + 50 * t + 12;  // after the facet normal
    for (int c = 0; c < 3; ++c) {
      double p[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = load_f32_le(triangle + 12 * c + 4 * k);  // float32 by the format, widened exactly
        if (!std::isfinite(p[k]))
          refuse(path, "triangle " + std::to_string(t) + " (byte " + std::to_string(84 + 50 * t) +
                           ") has a corner coordinate that is not a finite number (" +
                           (std::isnan(p[k]) ? "nan"
                            : p[k] > 0       ? "inf"
                                             : "-inf") +
                           ")");
      }
      welder.add_corner(p[0], p[1], p[2]);
    }
    welder.end_triangle();
  }
  return std::move(welder.out);
}

// solid NAME / facet normal N N N / outer loop / vertex X Y Z (three times) / endloop / endfacet / ... / endsolid,
// keywords in any case, as many solids as the file holds.
PolygonLists read_ascii(const std::string& path, std::string_view text) {
  enum class State { outside, in_solid, in_facet, in_loop, after_loop };
  State state = State::outside;
  Welder welder(text.size() / 40);
  Lines lines(text);
  std::string_view line;
  long long facet = 0, corners = 0, facet_line = 0, solids = 0;
  double corner[9];
  while (lines.next(line)) {
    Tokens tokens(line);
    std::string_view keyword;
    if (!tokens.next(keyword)) continue;
    const std::string where = lines.where();
    auto unexpected = [&](const char* expected) {
      refuse(path, where + ": " + quoted(keyword) + " where " + expected + " should be");
    };
    switch (state) {
      case State::outside:
        if (!keyword_is(keyword, "solid")) unexpected(solids == 0 ? "'solid'" : "'solid' or the end of the file");
        state = State::in_solid;
        ++solids;
        break;
      case State::in_solid:
        if (keyword_is(keyword, "endsolid")) {
          state = State::outside;
        } else if (keyword_is(keyword, "facet")) {
          state = State::in_facet;
          facet_line = lines.number();
        } else {
          unexpected("'facet' or 'endsolid'");
        }
        break;
      case State::in_facet: {
        std::string_view loop;
        if (!keyword_is(keyword, "outer") || !tokens.next(loop) || !keyword_is(loop, "loop"))
          unexpected("'outer loop'");
        state = State::in_loop;
        corners = 0;
        break;
      }
      case State::in_loop:
        if (keyword_is(keyword, "vertex")) {
          if (corners == 3)
            refuse(path, where + ": facet " + std::to_string(facet) + " (line " + std::to_string(facet_line) +
                             ") has more than 3 vertices; STL facets are triangles");
          const std::string subject = "facet " + std::to_string(facet) + " corner " + std::to_string(corners);
          for (int k = 0; k < 3; ++k) {
            std::string_view token;
            if (!tokens.next(token)) refuse(path, where + ": " + subject + " has fewer than 3 coordinates");
            const NumberStatus status = parse_double(token, corner[3 * corners + k]);
            if (status != NumberStatus::ok) refuse(path, where + ": " + coordinate_error(subject, token, status));
          }
          if (!tokens.at_end()) refuse(path, where + ": " + subject + " has more than 3 coordinates");
          ++corners;
        } else if (keyword_is(keyword, "endloop")) {
          if (corners != 3)
            refuse(path, where + ": facet " + std::to_string(facet) + " (line " + std::to_string(facet_line) +
                             ") has " + std::to_string(corners) + " vertices; STL facets are triangles");
          for (int c = 0; c < 3; ++c) welder.add_corner(corner[3 * c], corner[3 * c + 1], corner[3 * c + 2]);
          welder.end_triangle();
          state = State::after_loop;
        } else {
          unexpected("'vertex' or 'endloop'");
        }
        break;
      case State::after_loop:
        if (!keyword_is(keyword, "endfacet")) unexpected("'endfacet'");
        state = State::in_solid;
        ++facet;
        break;
    }
  }
  if (state == State::in_solid)
    refuse(path, "the file ends after " + std::to_string(facet) + " facets without 'endsolid' (truncated?)");
  if (state != State::outside)
    refuse(path, "the file ends inside facet " + std::to_string(facet) + " (line " + std::to_string(facet_line) +
                     "; truncated?)");
  if (facet == 0) refuse(path, "it contains no facets");
  return std::move(welder.out);
}

}  // namespace

PolygonLists read_stl(const std::string& path, std::string_view bytes) {
  if (bytes.size() >= 84 && 84 + 50 * static_cast<std::uint64_t>(load_u32_le(bytes.data() + 80)) == bytes.size())
    return read_binary(path, bytes);
  if (looks_ascii(bytes)) return read_ascii(path, bytes);
  return read_binary(path, bytes);
}

}  // namespace genusmap::io
