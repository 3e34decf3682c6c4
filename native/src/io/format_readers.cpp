#include "io/format_readers.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

namespace genusmap::io {

void refuse(const std::string& path, const std::string& why) {
  throw std::invalid_argument("cannot read '" + path + "': " + why);
}

std::string quoted(std::string_view token) {
  std::string shown(token.substr(0, 32));
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "'" + shown + (token.size() > 32 ? "...'" : "'");
}

bool Lines::next(std::string_view& line) {
  if (position_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', position_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(position_, stop - position_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  position_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++number_;
  return true;
}

namespace {
bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
}  // namespace

bool Tokens::next(std::string_view& token) {
  while (position_ < line_.size() && blank(line_[position_])) ++position_;
  if (position_ >= line_.size()) return false;
  const std::size_t start = position_;
  while (position_ < line_.size() && !blank(line_[position_])) ++position_;
  token = line_.substr(start, position_ - start);
  return true;
}

bool Tokens::at_end() {
  while (position_ < line_.size() && blank(line_[position_])) ++position_;
  return position_ >= line_.size();
}

std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

NumberStatus parse_double(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-' && first[1] != '+') ++first;
  if (first == last) return NumberStatus::not_a_number;
  const std::from_chars_result r = std::from_chars(first, last, value, std::chars_format::general);
  if (r.ptr != last) return NumberStatus::not_a_number;
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars reports both overflow and underflow; strtod tells them apart (underflow gives the nearest
    // subnormal or zero, which is the correctly rounded value)
    const std::string copy(first, last);
    value = std::strtod(copy.c_str(), nullptr);
    if (std::isinf(value)) return NumberStatus::too_large;
  } else if (r.ec != std::errc()) {
    return NumberStatus::not_a_number;
  }
  return std::isfinite(value) ? NumberStatus::ok : NumberStatus::not_finite;
}

bool parse_integer(std::string_view token, long long& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-' && first[1] != '+') ++first;
  if (first == last) return false;
  const std::from_chars_result r = std::from_chars(first, last, value);
  return r.ec == std::errc() && r.ptr == last;
}

std::string coordinate_error(const std::string& subject, std::string_view token, NumberStatus status) {
  const std::string head = subject + " has the coordinate " + quoted(token);
  switch (status) {
    case NumberStatus::ok:
      return head;
    case NumberStatus::not_a_number:
      return head + ", not a number";
    case NumberStatus::too_large:
      return head + ", beyond the range of a double";
    case NumberStatus::not_finite:
      return head + ", not a finite number";
  }
  return head;
}

std::string line_name(long long line) { return "line " + std::to_string(line); }

std::string_view without_bom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

void read_coordinates(Tokens& tokens, int count, long long vertex, const std::string& path, long long line,
                      std::vector<double>& out) {
  const auto where = [line] { return line_name(line); };
  for (int k = 0; k < count; ++k) {
    std::string_view token;
    if (!tokens.next(token))
      refuse(path, where() + ": vertex " + std::to_string(vertex) + " has " + std::to_string(k) + " coordinate" +
                       (k == 1 ? "" : "s") + ", not " + std::to_string(count));
    double x = 0.0;
    const NumberStatus status = parse_double(token, x);
    if (status != NumberStatus::ok)
      refuse(path, where() + ": " + coordinate_error("vertex " + std::to_string(vertex), token, status));
    out.push_back(x);
  }
}

std::size_t capped_reserve(long long declared, std::size_t min_bytes, std::size_t file_bytes) {
  if (declared <= 0) return 0;
  return std::min(static_cast<std::size_t>(declared), file_bytes / std::max<std::size_t>(min_bytes, 1) + 1);
}

}  // namespace genusmap::io
