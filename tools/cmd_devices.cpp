// `qtrace devices`: every Vulkan device, whether qtrace can use it, and why not.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"

namespace qtrace::cli {

void add_devices_command(CLI::App& app, Run& run) {
  auto* cmd = app.add_subcommand("devices", "List Vulkan devices and whether qtrace can use them");
  cmd->callback([&run] {
    run = [] {
      auto candidates = engine::list_devices();
      auto chosen = engine::choose_device(candidates, std::nullopt);
      if (candidates.empty()) std::printf("no Vulkan devices\n");
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        const auto& c = candidates[i];
        std::printf("[%d] %s (%s, %s, Vulkan %s)%s\n", c.index, c.name.c_str(), c.type.c_str(), c.driver.c_str(),
                    engine::version_string(c.api_version).c_str(), chosen && *chosen == i ? "  <- default" : "");
        for (const auto& r : c.rejections) std::printf("    rejected: %s\n", r.c_str());
      }
      return chosen ? kExitOk : kExitUsage;
    };
  });
}

}  // namespace qtrace::cli
