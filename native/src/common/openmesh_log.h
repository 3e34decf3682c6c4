#pragma once
// Internal: OpenMesh writes its diagnostics to global streams that go to std::cerr. Library code never prints, so
// those streams are redirected once, for the life of the process, into a buffer; while an OpenMeshLogCapture lives
// it owns that buffer and can put what OpenMesh said into an error message.

#include <mutex>
#include <string>

namespace genusmap {

class OpenMeshLogCapture {
 public:
  OpenMeshLogCapture();
  OpenMeshLogCapture(const OpenMeshLogCapture&) = delete;
  OpenMeshLogCapture& operator=(const OpenMeshLogCapture&) = delete;
  /// What OpenMesh said since this capture began, on one line.
  std::string text() const;

 private:
  std::lock_guard<std::mutex> lock_;
};

}  // namespace genusmap
