#include "panel_grid.h"

#include <algorithm>

namespace rb {

PanelGrid PanelGridOf(int panels, const PanelGridOptions& o) {
  PanelGrid g;
  const int n = std::max(panels, 1);
  g.columns = std::min(n, std::max(o.max_columns, 1));
  g.rows = (n + g.columns - 1) / g.columns;
  g.width_scale = std::max(1.0, o.panel_width * g.columns);
  g.height_scale = std::max(1.0, o.panel_height * g.rows + o.title_height);
  return g;
}

}  // namespace rb
