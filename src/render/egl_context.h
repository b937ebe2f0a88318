// A surfaceless EGL display and OpenGL 3.3 core context (private to render).
#pragma once

#include <string>

namespace facies::internal {

class EglContext {
 public:
  // Throws facies::Error when no EGL display can be opened or no GL 3.3 core context made.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  void MakeCurrent() const;

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace facies::internal
