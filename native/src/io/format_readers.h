#pragma once
// The four format readers behind read_polygons and the small text-scanning pieces they share.
//
// genusmap parses mesh files itself instead of through OpenMesh's readers (the project otherwise prefers OpenMesh
// I/O): OpenMesh 9.0 reads every coordinate into float32 (so float64 positions, promised end to end, are lost, and a
// coordinate beyond float32's range is dropped or left uninitialised), and its readers assert, loop, exhaust memory
// or print their own messages on corrupt files. These readers keep every coordinate exactly as a double (parsed with
// std::from_chars, correctly rounded), check every count and index against the file, and refuse malformed input with
// std::invalid_argument naming the file and the line (text formats) or element (binary formats).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "genusmap/io/read_polygons.h"

namespace genusmap::io {

/// Polygons as read, before they become a PolygonSoup.
struct PolygonLists {
  std::vector<double> coordinates;  ///< x, y, z of each vertex, one after another
  std::vector<int> loop_vertices;   ///< vertex indices of all polygons, one after another
  std::vector<int> polygon_sizes;   ///< corners per polygon
  std::size_t vertex_count() const { return coordinates.size() / 3; }
};

/// Each reader gets the file's path (for messages) and its whole content; it throws std::invalid_argument.
PolygonLists read_obj(const std::string& path, std::string_view text);
PolygonLists read_off(const std::string& path, std::string_view text);
PolygonLists read_ply(const std::string& path, std::string_view bytes);
PolygonLists read_stl(const std::string& path, std::string_view bytes);

/// Throws std::invalid_argument("cannot read 'PATH': WHY").
[[noreturn]] void refuse(const std::string& path, const std::string& why);

/// A token shown in a message: quoted, cut to 32 characters, non-printable bytes as '?'.
std::string quoted(std::string_view token);

/// Lines of a text, numbered from 1; a trailing '\r' is removed from each.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line);
  long long number() const { return number_; }  ///< number of the line last returned
  std::string where() const { return "line " + std::to_string(number_); }
  std::size_t offset() const { return position_; }  ///< where the next line starts

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  long long number_ = 0;
};

/// Blank-separated tokens of one line (blanks: space, tab, '\r', '\v', '\f').
class Tokens {
 public:
  explicit Tokens(std::string_view line) : line_(line) {}
  bool next(std::string_view& token);
  bool at_end();  ///< true if only blanks are left

 private:
  std::string_view line_;
  std::size_t position_ = 0;
};

/// The line up to its first '#' (OFF and OBJ comments).
std::string_view strip_comment(std::string_view line);

enum class NumberStatus { ok, not_a_number, too_large, not_finite };

/// Parses a whole token as the double nearest to it (decimal or scientific, optional sign, "inf"/"nan" give
/// not_finite, overflow gives too_large; underflow rounds to the nearest subnormal or zero).
NumberStatus parse_double(std::string_view token, double& value);

/// Parses a whole token as a (signed) decimal integer; false if it is not one or does not fit.
bool parse_integer(std::string_view token, long long& value);

/// Reads `count` coordinates of vertex `vertex` from `tokens` (line `line` of the file) into `out`; refuses a missing,
/// malformed, non-finite or out-of-range coordinate, naming the line and the vertex.
void read_coordinates(Tokens& tokens, int count, long long vertex, const std::string& path, long long line,
                      std::vector<double>& out);

/// "line N".
std::string line_name(long long line);

/// A text starting with a UTF-8 byte order mark, without it.
std::string_view without_bom(std::string_view text);

/// The message for a coordinate of `subject` (e.g. "vertex 3") that parse_double did not accept.
std::string coordinate_error(const std::string& subject, std::string_view token, NumberStatus status);

/// Capacity to reserve for `declared` items of at least `min_bytes` bytes each in a file of `file_bytes` bytes: a
/// header that lies about its counts cannot make the reader reserve more than the file could hold.
std::size_t capped_reserve(long long declared, std::size_t min_bytes, std::size_t file_bytes);

}  // namespace genusmap::io
