#pragma once
// Figures drawn by gnuplot. Each figure is a self-contained script beside its CSV data, which
// a user can edit and rerun (`gnuplot NAME.gp` in the folder) to restyle it.
#include <filesystem>
#include <map>
#include <string>

namespace rb {

struct GnuplotOptions {
  std::string executable = "gnuplot";
  // Figure sizes: SVG and PNG in pixels (PNG is drawn at 2x for print), PDF in inches.
  int width_px = 900, height_px = 520;
  double width_in = 7.0, height_in = 4.0;
  std::string font = "Helvetica";
  // false: write data and scripts but do not run gnuplot (tests on machines without it).
  bool render = true;

  bool IsValid(std::string* why) const;
};

struct Figure {
  std::string name;     // file stem: NAME.gp, NAME.svg, NAME.png, NAME.pdf
  std::string title;    // shown in index.html
  std::string caption;  // shown in index.html
  // The plotting commands (after the terminal is set); refers to data files by name. Sizes
  // are scaled with `width_scale`/`height_scale` to fit more panels.
  std::string body;
  double width_scale = 1, height_scale = 1;
  std::map<std::string, std::string> data;  // file name -> CSV content
};

// The whole NAME.gp: header, a loop over svg/png/pdf terminals, the body.
std::string GnuplotScript(const Figure& figure, const GnuplotOptions& options);

// Writes the data files and NAME.gp into `dir` and (if options.render) runs gnuplot there,
// producing NAME.svg/.png/.pdf: each is drawn under a temporary name and renamed into place,
// so a reader never sees half a figure. Returns gnuplot's warnings (usually empty); throws
// rb::Error with gnuplot's messages if it fails or an output is missing.
std::string RenderFigure(const Figure& figure, const std::filesystem::path& dir,
                  const GnuplotOptions& options);

// A gnuplot string literal that runs nothing whatever `text` holds: single-quoted (gnuplot
// expands `...` in double quotes through the shell), apostrophes as U+2019, control characters
// as spaces.
std::string GnuplotQuote(const std::string& text);

}  // namespace rb
