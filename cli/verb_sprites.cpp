// intent sprites: the SpriteWorld sprite library as a contact sheet.

#include <memory>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/sprites.hpp"

namespace intent::cli {

void add_sprites_verb(CLI::App& app) {
  struct Args {
    std::string png;
    int cell_px = 10;
    int zoom = 4;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = app.add_subcommand("sprites", "Draw all 100 SpriteWorld sprites on a labelled contact sheet");
  verb->add_option("--png", args->png, "Output picture")->required();
  verb->add_option("--cell-px", args->cell_px, "Pixels per cell, as the reward model sees them")->capture_default_str();
  verb->add_option("--zoom", args->zoom, "Magnification of each cell on the sheet")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  verb->callback([args] {
    check_output_path(args->png, "--png");
    worlds::write_png(args->png, worlds::SpriteRenderer(args->cell_px).contact_sheet(args->zoom));
  });
}

}  // namespace intent::cli
