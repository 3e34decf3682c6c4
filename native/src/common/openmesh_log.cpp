#include "common/openmesh_log.h"

#include <OpenMesh/Core/System/omstream.hh>
#include <iostream>

namespace genusmap {
namespace {
std::mutex& log_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

OpenMeshLogCapture::OpenMeshLogCapture() : lock_(log_mutex()) {
  for (auto* s : {&omerr(), &omout(), &omlog()}) {
    s->disconnect(std::cerr);
    s->disconnect(std::cout);
    s->connect(buffer_);
  }
}

OpenMeshLogCapture::~OpenMeshLogCapture() {
  for (auto* s : {&omerr(), &omout(), &omlog()}) {
    s->flush();
    s->disconnect(buffer_);
  }
}

std::string OpenMeshLogCapture::text() const {
  omerr().flush();
  std::string t = buffer_.str();
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  while (!t.empty() && t.back() == ' ') t.pop_back();
  return t;
}

}  // namespace genusmap
