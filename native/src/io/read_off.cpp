// ASCII OFF: a keyword ending in OFF (OFF, COFF, NOFF, STOFF, ...), "#vertices #faces [#edges]" on the same or the
// next line, one vertex per line (x y z, then optional normal, colour or texture values), one face per line (k, then
// k vertex indices, then optional colour values). '#' starts a comment; blank lines are skipped.
#include <string>

#include "io/format_readers.h"

namespace genusmap::io {
namespace {

// The next line that holds something besides blanks and comments, without its comment.
bool next_content(Lines& lines, std::string_view& line) {
  while (lines.next(line)) {
    line = strip_comment(line);
    Tokens probe(line);
    if (!probe.at_end()) return true;
  }
  return false;
}

// Two or three whole numbers and nothing else.
bool parse_counts(Tokens& tokens, long long& vertices, long long& faces) {
  std::string_view t[4];
  int n = 0;
  while (n < 4 && tokens.next(t[n])) ++n;
  if (n < 2 || n > 3) return false;
  long long edges = 0;
  return parse_integer(t[0], vertices) && parse_integer(t[1], faces) && (n == 2 || parse_integer(t[2], edges));
}

}  // namespace

PolygonLists read_off(const std::string& path, std::string_view text) {
  Lines lines(without_bom(text));
  std::string_view line;
  if (!next_content(lines, line)) refuse(path, "the file holds no OFF header (it is empty or only comments)");
  Tokens header(line);
  std::string_view keyword;
  header.next(keyword);
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF")
    refuse(path, lines.where() + ": it does not start with an OFF header");
  if (keyword.find('4') != std::string_view::npos || keyword.find('n') != std::string_view::npos)
    refuse(path, lines.where() + ": " + quoted(keyword) + " (4-dimensional or n-dimensional OFF) is not supported");
  long long n_vertices = 0, n_faces = 0;
  if (header.at_end()) {
    if (!next_content(lines, line)) refuse(path, "no vertex and face counts after the OFF header");
    Tokens counts(line);
    std::string_view first;
    Tokens probe(line);
    if (probe.next(first) && first == "BINARY")
      refuse(path, "binary OFF is not supported; save it as ASCII OFF, PLY or OBJ");
    if (!parse_counts(counts, n_vertices, n_faces))
      refuse(path, lines.where() + ": the line after the OFF header is not '#vertices #faces [#edges]'");
  } else {
    Tokens probe = header;
    std::string_view first;
    probe.next(first);
    if (first == "BINARY") refuse(path, "binary OFF is not supported; save it as ASCII OFF, PLY or OBJ");
    if (!parse_counts(header, n_vertices, n_faces))
      refuse(path, lines.where() + ": the OFF header line is not 'OFF #vertices #faces [#edges]'");
  }
  if (n_vertices < 0 || n_faces < 0) refuse(path, lines.where() + ": negative vertex or face count");
  if (n_vertices == 0 || n_faces == 0)
    refuse(path, std::string("it contains no ") + (n_vertices == 0 ? "vertices" : "faces"));
  if (n_vertices > (1LL << 31) - 1 || n_faces > (1LL << 31) - 1)
    refuse(path, lines.where() + ": it declares " + std::to_string(n_vertices) + " vertices and " +
                     std::to_string(n_faces) + " faces, more than genusmap can index");
  auto ended = [&](const std::string& after) {
    refuse(path, "it declares " + std::to_string(n_vertices) + " vertices and " + std::to_string(n_faces) +
                     " faces but ends after " + after);
  };

  PolygonLists out;
  out.coordinates.reserve(3 * capped_reserve(n_vertices, 6, text.size()));
  for (long long v = 0; v < n_vertices; ++v) {
    if (!next_content(lines, line)) ended(std::to_string(v) + " vertex lines");
    Tokens tokens(line);
    read_coordinates(tokens, 3, v, path, lines.number(), out.coordinates);
  }
  out.polygon_sizes.reserve(capped_reserve(n_faces, 6, text.size()));
  out.loop_vertices.reserve(3 * capped_reserve(n_faces, 6, text.size()));
  for (long long f = 0; f < n_faces; ++f) {
    if (!next_content(lines, line))
      ended(std::to_string(n_vertices) + " vertex lines and " + std::to_string(f) + " face lines");
    Tokens tokens(line);
    std::string_view token;
    long long k = 0;
    tokens.next(token);
    if (!parse_integer(token, k) || k < 0)
      refuse(path, lines.where() + ": face " + std::to_string(f) + " starts with " + quoted(token) +
                       ", not its vertex count");
    long long listed = 0;
    for (; listed < k && tokens.next(token); ++listed) {
      long long index = 0;
      if (!parse_integer(token, index))
        refuse(path, lines.where() + ": face " + std::to_string(f) + " has the vertex index " + quoted(token) +
                         ", not a whole number");
      if (index < 0 || index >= n_vertices)
        refuse(path, lines.where() + ": face " + std::to_string(f) + " uses vertex " + std::to_string(index) +
                         " but the file has " + std::to_string(n_vertices) + " vertices (0 to " +
                         std::to_string(n_vertices - 1) + ")");
      out.loop_vertices.push_back(static_cast<int>(index));
    }
    if (listed < k)
      refuse(path, lines.where() + ": face " + std::to_string(f) + " declares " + std::to_string(k) +
                       " vertices but lists " + std::to_string(listed));
    out.polygon_sizes.push_back(static_cast<int>(k));
  }
  return out;
}

}  // namespace genusmap::io
