#pragma once

// glTF 2.0 import (.gltf with data URIs or external buffers, and .glb) through tinygltf, which
// only gltf_import.cpp includes: it is heavy to compile.

#include "character_asset.h"
#include "gltf_texture.h"

#include <engine/image.h>

#include <filesystem>

namespace character {

// The file's default scene (or its first) as a character: every node a joint, each mesh
// primitive a SkinnedMesh, each animation a Clip, each material its base colour factor.
// Weights that do not sum to 1 are renormalised. A malformed file (bad JSON, a buffer shorter
// than declared, an accessor past its buffer view, a joint index past the skin, a key time or
// value that is not finite, times that do not increase) throws engine::Error naming the file
// and the element ("animation 0 sampler 1: ...").
CharacterAsset importGltf(const std::filesystem::path& file);

// The image of a glTF texture, decoded to linear light through the engine's image I/O
// (engine::readImage, engine::readImageFromMemory: the size limits of <engine/image.h>),
// and its sampler's wrap modes (repeat without a sampler).
struct GltfTextureImage {
    engine::Image image;
    TextureWrap wrapS = TextureWrap::Repeat;
    TextureWrap wrapT = TextureWrap::Repeat;
};
// Texture `texture` of the file: its image embedded in a buffer view, in a data URI, or in a
// file beside the glTF file (PNG or JPEG). Throws engine::Error naming the glTF file and the
// texture, image or sampler: no such texture or image, an unknown wrap mode or MIME type, a
// missing or undecodable image file.
GltfTextureImage readGltfTexture(const std::filesystem::path& file, int texture);

}  // namespace character
