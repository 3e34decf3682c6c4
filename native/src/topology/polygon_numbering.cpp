#include "genusmap/topology/polygon_numbering.h"

#include <cctype>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace genusmap {
namespace {

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The triangle index of a "face <t>" starting at `at` (the "f"), with `end` just past its digits; -1 if there is
// none there or it lies outside tri_polygon.
std::int64_t face_number_at(const std::string& text, size_t at, const VectorXi& tri_polygon, size_t& end) {
  static const std::string word = "face ";
  if (text.compare(at, word.size(), word) != 0 || (at > 0 && is_word_char(text[at - 1]))) return -1;
  size_t i = at + word.size();
  std::int64_t value = 0;
  const size_t first_digit = i;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && i - first_digit < 12)
    value = 10 * value + (text[i++] - '0');
  if (i == first_digit || (i < text.size() && is_word_char(text[i]))) return -1;
  if (value >= tri_polygon.size()) return -1;
  end = i;
  return value;
}

}  // namespace

void check_tri_polygon(const VectorXi& tri_polygon, Eigen::Index triangles, std::int64_t largest) {
  if (tri_polygon.size() != triangles)
    throw std::invalid_argument("the triangle-to-polygon map has " + std::to_string(tri_polygon.size()) +
                                " entries but the mesh has " + std::to_string(triangles) + " triangles");
  for (Eigen::Index t = 0; t < triangles; ++t)
    if (tri_polygon[t] < 0 || tri_polygon[t] > largest)
      throw std::invalid_argument("the triangle-to-polygon map gives triangle " + std::to_string(t) + " polygon " +
                                  std::to_string(tri_polygon[t]) + ", outside 0.." + std::to_string(largest));
}

std::string polygon_wording(const std::string& message, const VectorXi& tri_polygon) {
  std::string out;
  out.reserve(message.size() + 16);
  static const std::string plural = "face(s)";
  for (size_t i = 0; i < message.size();) {
    size_t end = 0;
    const std::int64_t t = face_number_at(message, i, tri_polygon, end);
    if (t >= 0) {
      out += "polygon " + std::to_string(tri_polygon[static_cast<Eigen::Index>(t)]);
      i = end;
      if (message.compare(i, 2, " (") == 0) {  // the triangle's vertices follow
        out += " (triangle ";
        i += 2;
      }
      continue;
    }
    if (message.compare(i, plural.size(), plural) == 0 && (i == 0 || !is_word_char(message[i - 1]))) {
      out += "triangle(s)";
      i += plural.size();
      continue;
    }
    out += message[i++];
  }
  return out;
}

void number_findings_by_polygon(Findings& findings, const VectorXi& tri_polygon) {
  for (auto* list : {&findings.repairs, &findings.warnings})
    for (Finding& f : *list) {
      bool names_example = false;
      for (size_t i = 0, end = 0; i < f.message.size() && !names_example; ++i)
        names_example = f.example >= 0 && face_number_at(f.message, i, tri_polygon, end) == f.example;
      f.message = polygon_wording(f.message, tri_polygon);
      if (names_example) f.example = tri_polygon[static_cast<Eigen::Index>(f.example)];
    }
}

}  // namespace genusmap
