#include "common/openmesh_log.h"

#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <iostream>
#include <ostream>
#include <streambuf>

namespace genusmap {
namespace {

std::mutex& log_mutex() {
  static std::mutex m;
  return m;
}

// Keeps the first few kilobytes written to it and drops the rest: some OpenMesh readers write a message per bad
// token, which for a large corrupt file would otherwise grow without bound.
class BoundedBuffer : public std::streambuf {
 public:
  std::string text;
  void clear() { text.clear(); }

 protected:
  int_type overflow(int_type c) override {
    if (c != traits_type::eof() && text.size() < kLimit) text.push_back(static_cast<char>(c));
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const auto room = static_cast<std::streamsize>(kLimit - std::min(kLimit, text.size()));
    text.append(s, static_cast<size_t>(std::min(room, n)));
    return n;
  }

 private:
  static constexpr size_t kLimit = 4096;
};

struct BoundedStream {
  BoundedBuffer buffer;
  std::ostream stream{&buffer};
};

// Connected once: OpenMesh's multiplexer allocates a target per connect, so connecting per call would leak.
BoundedStream& log_buffer() {
  static BoundedStream* buffer = [] {
    auto* b = new BoundedStream;  // lives as long as OpenMesh's static streams may write to it
    for (auto* s : {&omerr(), &omout(), &omlog()}) {
      s->disconnect(std::cerr);
      s->disconnect(std::clog);
      s->disconnect(std::cout);
      s->connect(b->stream);
    }
    return b;
  }();
  return *buffer;
}

}  // namespace

OpenMeshLogCapture::OpenMeshLogCapture() : lock_(log_mutex()) { log_buffer().buffer.clear(); }

std::string OpenMeshLogCapture::text() const {
  for (auto* s : {&omerr(), &omout(), &omlog()}) s->flush();
  std::string t = log_buffer().buffer.text;
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  while (!t.empty() && t.back() == ' ') t.pop_back();
  return t;
}

}  // namespace genusmap
