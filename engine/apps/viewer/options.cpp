#include "options.h"

namespace viewer {

using render_cli::parseBoundedInt;

Options parseOptions(const std::vector<std::string>& arguments) {
    Options options;
    render_cli::ArgumentCursor cursor(arguments);
    while (cursor.next()) {
        const std::string& argument = cursor.argument();
        const auto value = [&]() -> const std::string& { return cursor.value(); };
        if (argument == "-h" || argument == "--help") {
            options.help = true;
        } else if (argument == "--headless") {
            options.headless = true;
        } else if (argument == "-o" || argument == "--output") {
            options.output = value();
        } else if (argument == "--mask") {
            options.mask = value();
        } else if (argument == "--width") {
            options.width = parseBoundedInt(argument, value(), 1, engine::kMaxImageSide);
        } else if (argument == "--height") {
            options.height = parseBoundedInt(argument, value(), 1, engine::kMaxImageSide);
        } else if (argument == "--frames") {
            options.frames = render_cli::parseFrameRange(value());
        } else if (argument == "--exit-after") {
            options.exitAfter = parseBoundedInt(argument, value(), 1, 1000000);
        } else if (argument == "--screenshot") {
            options.screenshot = value();
        } else if (argument == "--screenshot-window") {
            options.screenshotWindow = true;
        } else if (argument == "--camera") {
            options.camera = value();
        } else if (argument == "--samples") {
            options.samples = parseBoundedInt(argument, value(), 1, 32);
        } else if (argument == "--pixel-error") {
            options.pixelError = float(render_cli::parseBoundedNumber(argument, value(), 0.05, 1000.0));
        } else if (argument == "--triangle-budget") {
            options.triangleBudget = parseBoundedInt(argument, value(), 0, 1 << 30);
        } else if (argument == "--frame-time") {
            options.frameTimeTargetMs = render_cli::parseBoundedNumber(argument, value(), 0.0, 60000.0);
        } else if (argument == "--no-shadows") {
            options.shadows = false;
        } else if (argument == "--offline") {
            options.offline = true;
        } else if (argument == "--tessellate") {
            options.raycast = false;
        } else if (argument == "--exact-csg") {
            options.raycastCostly = true;
        } else if (argument == "--skeletons") {
            options.skeletons = true;
        } else if (argument == "--cpu-skinning") {
            options.gpuSkinning = false;
        } else if (argument == "--shader-dir") {
            options.shaderDir = value();
        } else if (argument == "--plugin-path") {
            for (std::filesystem::path& folder : render_cli::parsePluginPath(value())) options.pluginPaths.push_back(std::move(folder));
        } else if (argument == "--cache") {
            options.cache = value();
        } else if (argument == "--strict-import") {
            options.strictImport = true;
        } else if (argument == "-q" || argument == "--quiet") {
            options.quiet = true;
        } else {
            cursor.takeScene(options.scene);
        }
    }
    if (options.help) return options;
    if (options.scene.empty()) throw UsageError("no scene file given");
    if (options.headless) {
        if (options.output.empty()) throw UsageError("--headless needs -o OUT.png");
        if (options.exitAfter || options.screenshot || options.offline)
            throw UsageError("--exit-after, --screenshot and --offline are for the window; with --headless use -o");
    } else {
        if (!options.output.empty() || options.mask || options.frames)
            throw UsageError("-o, --mask and --frames need --headless");
        if (options.screenshotWindow && !options.screenshot) throw UsageError("--screenshot-window needs --screenshot OUT");
    }
    return options;
}

std::string usage() {
    return R"(usage: viewer SCENE [options]
       viewer SCENE --headless -o OUT.png [--mask MASK.png] [--frames A-B[:S]] [options]

Draws a scene file with OpenGL: in a window you can navigate (docs/viewer.md lists every
control), or headless through OSMesa into an image.

      --headless         draw without a window or display (OSMesa, Mesa's llvmpipe)
  -o, --output OUT       --headless: the image to write (.png, .exr, ...); with --frames
                         OUT.####.ext per frame
      --mask MASK        --headless: 8-bit mask, 255 where a pixel centre sees geometry
      --frames A-B[:S]   --headless: frames A to B every S; default: the scene's first frame
      --width W          image or window width (default: the scene's render.width; windows
                         are enlarged to at least 800 pixels on their longer side)
      --height H         image or window height
      --camera NAME      start with this scene camera (default: render.camera, else the first)
      --samples N        MSAA samples per pixel, 1..32 (default 4; clamped to the driver's)
      --no-shadows       no shadow maps
      --pixel-error P    level of detail (the terrain): the largest error on screen, in
                         pixels, 0.05..1000 (default 1; the [ and ] keys halve and double it)
      --triangle-budget N  level of detail: the most triangles a shape may give, 0 for no
                         limit (default 500000); past it detail goes where it shows most
      --frame-time MS    window: while the view moves, frames slower than MS milliseconds
                         draw at a lower resolution, without MSAA and with a smaller triangle
                         budget, until the view rests (default 100; 0: always full quality)
      --tessellate       draw shapes that offer GLSL ray-casting (spheres) as triangles
      --exact-csg        ray-cast CSG solids with the renderer's interval booleans: exact
                         silhouettes and holes, but seconds a frame on a software rasterizer
                         (default: their tessellation)
      --skeletons        draw skinned characters' skeletons over the scene (the K key)
      --cpu-skinning     draw skinned characters from their CPU-skinned triangles instead of
                         skinning them in the vertex shader
      --exit-after N     window: draw N frames, then exit (with --screenshot: save the last)
      --screenshot OUT   window: the image --exit-after saves, and where the screenshot keys
                         write (default: viewer-NNNN.png in the current folder); it holds
                         the scene as drawn, without the status line
      --screenshot-window  the screenshot is the whole window as shown, status line included
      --offline          window: start in the offline view (the R key), the Embree renderer
                         accumulating samples of the current view
      --shader-dir DIR   the GLSL shaders (default: $ENGINE_SHADER_DIR, else the shaders
                         folder beside the executable's folder, else the source tree's)
      --plugin-path DIRS ':'-separated plugin folders (as render)
      --cache DIR        read simulated geometries' states from a folder render --bake wrote
      --strict-import    import warnings of meshes are errors (as render)
  -q, --quiet            no summary lines
  -h, --help             show this text

Exit status: 0 on success, 1 on an error in the scene, in OpenGL or a shader, or when no
display is available for a window; 2 on a wrong command line.
)";
}

}  // namespace viewer
