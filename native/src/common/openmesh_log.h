#pragma once
// Internal: OpenMesh writes its diagnostics to a global stream that goes to std::cerr. Library code never prints,
// so while an OpenMesh call runs its messages are collected here instead and can be put into an error message.

#include <mutex>
#include <sstream>
#include <string>

namespace genusmap {

class OpenMeshLogCapture {
 public:
  OpenMeshLogCapture();
  ~OpenMeshLogCapture();
  OpenMeshLogCapture(const OpenMeshLogCapture&) = delete;
  OpenMeshLogCapture& operator=(const OpenMeshLogCapture&) = delete;
  /// What OpenMesh said so far, on one line.
  std::string text() const;

 private:
  std::lock_guard<std::mutex> lock_;
  std::ostringstream buffer_;
};

}  // namespace genusmap
