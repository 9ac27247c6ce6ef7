// `macsi catalogue`: lists the objects the simulated world can put on the table.
#include <cstdio>

#include "macsi/apps/commands.h"
#include "macsi/sim/catalogue.h"

namespace macsi::apps {

void AddCatalogueCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("catalogue", "List the simulated objects (ids, names, resting sides)");
  cmd->callback([] {
    const sim::ObjectCatalogue cat = sim::LoadDefaultCatalogue();
    std::printf("%-18s %-26s %s\n", "id", "name", "resting sides");
    for (const std::string& id : cat.ids()) {
      const sim::ObjectSpec& s = cat.Get(id);
      std::string sides;
      for (const auto& side : s.sides) sides += (sides.empty() ? "" : ", ") + side.name;
      std::printf("%-18s %-26s %s\n", id.c_str(), s.name.c_str(), sides.c_str());
    }
  });
}

}  // namespace macsi::apps
