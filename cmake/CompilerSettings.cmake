# Warnings, -Werror and sanitizers applied to every target of the project.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# Nothing here relies on interposing symbols, so let calls between the engine library's own
# exported functions be direct (and inlinable) instead of going through the PLT.
add_compile_options(-fno-semantic-interposition)
if(ENGINE_WERROR)
  add_compile_options(-Werror)
endif()
if(ENGINE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
