// Preloaded (LD_PRELOAD) into the processes of `tools/test.sh --sanitize`, and built only there.
// The Vulkan loader unloads the driver (lavapipe) and the validation layer with dlclose() when an
// instance is destroyed. LeakSanitizer runs at exit, when their code is gone: it cannot name the
// library of their allocations, so tests/sanitizer/lsan.supp could not match them by library and
// they would look like leaks of the executable. Opening both once more with RTLD_NODELETE keeps
// them mapped until exit. RTLD_LOCAL keeps their symbols out of the global scope (preloading the
// libraries themselves would let their vk* entry points shadow the loader's). Processes without
// AddressSanitizer (the shell, Xvfb, ctest) are left alone.
#include <dlfcn.h>

#include <initializer_list>

namespace {

__attribute__((constructor)) void keep_vulkan_libraries() {
  if (dlsym(RTLD_DEFAULT, "__asan_init") == nullptr) return;
  for (const char* library : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"}) {
    dlopen(library, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);  // absent libraries are simply not kept
  }
}

}  // namespace
