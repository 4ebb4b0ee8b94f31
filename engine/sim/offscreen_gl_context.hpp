#pragma once
// An OpenGL context without any display (Mesa's OSMesa, software rendering), current on the
// calling thread while the object lives. MuJoCo's renderer draws into its own framebuffer
// object inside it.

namespace frogger {

class OffscreenGlContext {
 public:
  /// InputError-free by design: throws std::runtime_error when OSMesa cannot make a context.
  OffscreenGlContext(int width, int height);
  ~OffscreenGlContext();
  OffscreenGlContext(const OffscreenGlContext&) = delete;
  OffscreenGlContext& operator=(const OffscreenGlContext&) = delete;

 private:
  void* context_ = nullptr;  // OSMesaContext
  unsigned char* buffer_ = nullptr;
};

}  // namespace frogger
