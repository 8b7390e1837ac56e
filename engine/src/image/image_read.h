#pragma once

// Reading an image with hints for its reader. Internal to the engine library.

#include <engine/image.h>

#include <OpenImageIO/imageio.h>

namespace engine {

// readImage() with `config` handed to the reader as it opens the file: OpenImageIO's
// open-time configuration, e.g. fic:scale, the size a .fic file is decoded at (docs/fic.md).
Image readImage(const std::filesystem::path& path, const OIIO::ImageSpec& config);

}  // namespace engine
