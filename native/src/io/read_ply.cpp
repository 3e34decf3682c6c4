// PLY (ascii, binary_little_endian, binary_big_endian 1.0): the header's elements and properties are parsed, every
// element of the body is walked property by property (so unknown elements and properties are skipped correctly), the
// 'vertex' element's x, y, z (any numeric type, widened exactly to double) and the 'face' element's 'vertex_indices'
// (or 'vertex_index') list are kept.
#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "io/format_readers.h"

namespace genusmap::io {
namespace {

enum class Type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool type_named(std::string_view name, Type& type) {
  static const std::array<std::pair<std::string_view, Type>, 16> names = {{{"char", Type::int8},
                                                                           {"int8", Type::int8},
                                                                           {"uchar", Type::uint8},
                                                                           {"uint8", Type::uint8},
                                                                           {"short", Type::int16},
                                                                           {"int16", Type::int16},
                                                                           {"ushort", Type::uint16},
                                                                           {"uint16", Type::uint16},
                                                                           {"int", Type::int32},
                                                                           {"int32", Type::int32},
                                                                           {"uint", Type::uint32},
                                                                           {"uint32", Type::uint32},
                                                                           {"float", Type::float32},
                                                                           {"float32", Type::float32},
                                                                           {"double", Type::float64},
                                                                           {"float64", Type::float64}}};
  for (const auto& [n, t] : names)
    if (n == name) {
      type = t;
      return true;
    }
  return false;
}

std::size_t size_of(Type type) {
  switch (type) {
    case Type::int8:
    case Type::uint8:
      return 1;
    case Type::int16:
    case Type::uint16:
      return 2;
    case Type::int32:
    case Type::uint32:
    case Type::float32:
      return 4;
    case Type::float64:
      return 8;
  }
  return 1;
}

bool is_float(Type type) { return type == Type::float32 || type == Type::float64; }

enum class Format { ascii, binary_little_endian, binary_big_endian };

struct Property {
  std::string name;
  Type type = Type::float32;  // of the value, or of each list item
  bool is_list = false;
  Type count_type = Type::uint8;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;  // first byte after end_header's line
  long long lines = 0;          // lines the header takes
};

bool name_ok(std::string_view n) {
  if (n.empty() || n.size() >= 64) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

Header read_header(const std::string& path, std::string_view bytes) {
  auto fail = [&](const std::string& why) { refuse(path, "broken PLY header: " + why); };
  Header header;
  Lines lines(bytes);
  std::string_view line;
  if (!lines.next(line) || line != "ply") fail("it does not start with 'ply'");
  bool format = false;
  long long declared = 0;
  while (lines.next(line)) {
    const std::string where = "line " + std::to_string(lines.number());
    if (lines.offset() > (1u << 16)) fail("no end_header in the first 64 KiB");
    for (char c : line)
      if (!(c == '\t' || (c >= 0x20 && c < 0x7f))) fail(where + " holds bytes that are not text");
    Tokens split(line);
    std::vector<std::string_view> tokens;
    for (std::string_view t; split.next(t);) tokens.push_back(t);
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    if (keyword == "end_header") {
      if (tokens.size() != 1) fail(where + " is not just 'end_header'");
      if (!format) fail("no format line");
      if (header.elements.empty()) fail("no element");
      if (declared > static_cast<long long>(bytes.size()))
        fail("its elements cannot fit in a file of " + std::to_string(bytes.size()) + " bytes");
      header.body_offset = lines.offset();
      header.lines = lines.number();
      return header;
    }
    // a keyword inside a line is a sign of a header whose line breaks were lost
    for (std::size_t k = 1; k < tokens.size(); ++k)
      if (tokens[k] == "element" || tokens[k] == "property" || tokens[k] == "format" || tokens[k] == "end_header" ||
          tokens[k] == "comment" || tokens[k] == "obj_info")
        fail(where + " holds the keyword " + quoted(tokens[k]) + " in the middle");
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      if (tokens.size() != 3 || tokens[2] != "1.0")
        fail(where + " is not 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (tokens[1] == "ascii")
        header.format = Format::ascii;
      else if (tokens[1] == "binary_little_endian")
        header.format = Format::binary_little_endian;
      else if (tokens[1] == "binary_big_endian")
        header.format = Format::binary_big_endian;
      else
        fail(where + " is not 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      format = true;
    } else if (keyword == "element") {
      long long count = 0;
      if (tokens.size() != 3 || !name_ok(tokens[1]) || !parse_integer(tokens[2], count) || count < 0 ||
          count > (1LL << 40))
        fail(where + " is not 'element NAME COUNT'");
      declared += count;  // every element takes at least one byte
      header.elements.push_back({std::string(tokens[1]), count, {}});
    } else if (keyword == "property") {
      if (header.elements.empty()) fail("a property before any element on " + where);
      Property p;
      if (tokens.size() == 5 && tokens[1] == "list") {
        if (!type_named(tokens[2], p.count_type) || is_float(p.count_type) || !type_named(tokens[3], p.type) ||
            !name_ok(tokens[4]))
          fail(where + " is not 'property list INTEGER-TYPE TYPE NAME'");
        p.is_list = true;
        p.name = tokens[4];
      } else if (tokens.size() == 3 && type_named(tokens[1], p.type) && name_ok(tokens[2])) {
        p.name = tokens[2];
      } else {
        fail(where + " is not 'property TYPE NAME' nor 'property list TYPE TYPE NAME'");
      }
      header.elements.back().properties.push_back(p);
    } else {
      fail("unexpected " + quoted(keyword) + " on " + where);
    }
  }
  fail("no end_header");
  return header;
}

// One element of the body, e.g. vertex 3, named only when a message needs it.
struct Item {
  const std::string& element;
  long long index;
  std::string name() const { return element + " " + std::to_string(index); }
};

// Values of an ascii body: blank-separated numbers, any number per line.
class AsciiValues {
 public:
  AsciiValues(const std::string& path, std::string_view bytes, const Header& header) : path_(path), lines_(bytes) {
    std::string_view skip;
    for (long long k = 0; k < header.lines; ++k) lines_.next(skip);
  }
  // Reads one value of `type` for `what` (e.g. "vertex 3"); integer types must hold whole numbers, floating-point
  // ones may be anything parse_double accepts, `token` is kept for messages.
  NumberStatus next(Type type, const Item& what, double& value) {
    for (;;) {
      if (tokens_.next(token_)) break;
      std::string_view line;
      if (!lines_.next(line)) refuse(path_, "the file ends inside " + what.name());
      tokens_ = Tokens(line);
    }
    if (!is_float(type)) {
      long long n = 0;
      if (!parse_integer(token_, n))
        refuse(path_, where() + ": " + what.name() + " holds " + quoted(token_) + ", not a whole number");
      value = static_cast<double>(n);
      return NumberStatus::ok;
    }
    return parse_double(token_, value);
  }
  std::string value_error(const Item& what) const {
    return where() + ": " + what.name() + " holds " + quoted(token_) + ", not a number in the range of a double";
  }
  // Each element is one line (its values may continue on the next lines): values left over mean the line does not
  // follow the header.
  void end_item(const Item& what) {
    if (!tokens_.at_end())
      refuse(path_, where() + ": " + what.name() + " holds more values than the header declares for it");
    tokens_ = Tokens(std::string_view());
  }
  std::string where() const { return lines_.where(); }
  std::string at() const { return where() + ": "; }  ///< prefix of a message about the value just read
  std::string coordinate_error(long long vertex, NumberStatus status) const {
    return where() + ": " + io::coordinate_error("vertex " + std::to_string(vertex), token_, status);
  }

 private:
  const std::string& path_;
  Lines lines_;
  Tokens tokens_{std::string_view()};
  std::string_view token_;
};

// Values of a binary body, in the file's byte order.
class BinaryValues {
 public:
  BinaryValues(const std::string& path, std::string_view bytes, const Header& header)
      : path_(path), bytes_(bytes), position_(header.body_offset) {
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    swap_ = (first == 1) != (header.format == Format::binary_little_endian);
  }
  NumberStatus next(Type type, const Item& what, double& value) {
    const std::size_t n = size_of(type);
    if (bytes_.size() - position_ < n) refuse(path_, "the file ends inside " + what.name());
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + position_, n);
    position_ += n;
    if (swap_)
      for (std::size_t k = 0; k < n / 2; ++k) std::swap(raw[k], raw[n - 1 - k]);
    switch (type) {
      case Type::int8:
        value = static_cast<std::int8_t>(raw[0]);
        break;
      case Type::uint8:
        value = raw[0];
        break;
      case Type::int16:
        value = load<std::int16_t>(raw);
        break;
      case Type::uint16:
        value = load<std::uint16_t>(raw);
        break;
      case Type::int32:
        value = load<std::int32_t>(raw);
        break;
      case Type::uint32:
        value = load<std::uint32_t>(raw);
        break;
      case Type::float32:
        value = load<float>(raw);
        break;
      case Type::float64:
        value = load<double>(raw);
        break;
    }
    return std::isfinite(value) ? NumberStatus::ok : NumberStatus::not_finite;
  }
  std::string at() const { return ""; }
  void end_item(const Item&) {}
  std::string value_error(const Item& what) const { return what.name() + " holds a value that is not a number"; }
  std::string coordinate_error(long long vertex, NumberStatus) const {
    return "vertex " + std::to_string(vertex) + " has a coordinate that is not a finite number";
  }

 private:
  template <class T>
  static double load(const unsigned char* raw) {
    T t;
    std::memcpy(&t, raw, sizeof(T));
    return static_cast<double>(t);
  }
  const std::string& path_;
  std::string_view bytes_;
  std::size_t position_;
  bool swap_ = false;
};

template <class Values>
PolygonLists read_body(const std::string& path, const Header& header, Values& values) {
  PolygonLists out;
  long long n_vertices = -1;
  for (const Element& e : header.elements)
    if (e.name == "vertex") n_vertices = e.count;
  if (n_vertices > INT_MAX) refuse(path, "it declares more vertices than genusmap can index");
  bool vertices_seen = false, faces_seen = false;
  for (const Element& element : header.elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    if ((is_vertex && vertices_seen) || (is_face && faces_seen))
      refuse(path, "the header declares two '" + element.name + "' elements");
    int axis[3] = {-1, -1, -1};  // property index of x, y, z
    int indices = -1;            // property index of the face's vertex list
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      if (is_vertex && !p.is_list && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z')
        axis[p.name[0] - 'x'] = static_cast<int>(k);
      if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index") && indices < 0)
        indices = static_cast<int>(k);
    }
    auto coordinate_of = [&](std::size_t k) {
      for (int a = 0; a < 3; ++a)
        if (axis[a] == static_cast<int>(k)) return a;
      return -1;
    };
    if (is_vertex) {
      for (int a = 0; a < 3; ++a)
        if (axis[a] < 0) refuse(path, std::string("the vertex element has no '") + char('x' + a) + "' property");
      out.coordinates.resize(3 * static_cast<std::size_t>(element.count));
      vertices_seen = true;
    }
    if (is_face) {
      if (indices < 0) refuse(path, "the face element has no 'vertex_indices' list");
      out.polygon_sizes.reserve(static_cast<std::size_t>(element.count));
      out.loop_vertices.reserve(3 * static_cast<std::size_t>(element.count));
      faces_seen = true;
    }
    for (long long i = 0; i < element.count; ++i) {
      const Item what{element.name, i};
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        double value = 0.0;
        if (!p.is_list) {
          const NumberStatus status = values.next(p.type, what, value);
          const int a = is_vertex ? coordinate_of(k) : -1;
          if (a >= 0) {
            if (status != NumberStatus::ok) refuse(path, values.coordinate_error(i, status));
            out.coordinates[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(a)] = value;
          } else if (status == NumberStatus::not_a_number || status == NumberStatus::too_large) {
            refuse(path, values.value_error(what));  // other values may be nan or inf, but must be numbers
          }
          continue;
        }
        double count = 0.0;
        values.next(p.count_type, what, count);  // an integer type: refused there unless a whole number
        if (count < 0 || count > INT_MAX)
          refuse(path, values.at() + what.name() + " has a list of " + std::to_string(static_cast<long long>(count)) +
                           " items");
        const bool keep = is_face && static_cast<int>(k) == indices;
        for (long long j = 0; j < static_cast<long long>(count); ++j) {
          const NumberStatus status = values.next(p.type, what, value);
          if (status == NumberStatus::not_a_number || status == NumberStatus::too_large)
            refuse(path, values.value_error(what));
          if (!keep) continue;
          if (value != std::floor(value) || value < 0 || value >= static_cast<double>(n_vertices))
            refuse(path, values.at() + "face " + std::to_string(i) + " uses vertex " +
                             (std::isfinite(value) ? std::to_string(static_cast<long long>(std::floor(value)))
                                                   : std::string("'not a number'")) +
                             (value != std::floor(value) && std::isfinite(value) ? " (not a whole number)" : "") +
                             " but the file has " + std::to_string(std::max(n_vertices, 0LL)) + " vertices");
          out.loop_vertices.push_back(static_cast<int>(value));
        }
        if (keep) out.polygon_sizes.push_back(static_cast<int>(count));
      }
      values.end_item(what);
    }
  }
  if (n_vertices <= 0) refuse(path, "it contains no vertices");
  if (out.polygon_sizes.empty()) {
    for (const Element& e : header.elements)
      if (e.name == "tristrips")
        refuse(path,
               "its faces are triangle strips ('tristrips'), which genusmap does not read; save it with a "
               "'face' element");
    refuse(path, "it contains no faces");
  }
  return out;
}

}  // namespace

PolygonLists read_ply(const std::string& path, std::string_view bytes) {
  const Header header = read_header(path, bytes);
  if (header.format == Format::ascii) {
    AsciiValues values(path, bytes, header);
    return read_body(path, header, values);
  }
  BinaryValues values(path, bytes, header);
  return read_body(path, header, values);
}

}  // namespace genusmap::io
