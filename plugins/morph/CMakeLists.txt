# The morph texture (docs/2d-animation.md): a Beier–Neely morph between two images that runs
# over scene time, on the anim2d library.
engine_add_plugin(morph SOURCES morph.cpp LIBRARIES anim2d)
