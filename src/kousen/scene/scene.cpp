#include "kousen/scene/scene.h"

namespace kousen {

Camera CameraSpec::make(int width, int height) const {
  const ScreenWindow window =
      screen ? *screen : ScreenWindow::fromFov(fovDegrees.value_or(40.0f), float(width) / height);
  return Camera(eye, view, up, window, width, height, lens);
}

}  // namespace kousen
