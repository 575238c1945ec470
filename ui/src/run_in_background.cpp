#include "run_in_background.h"

namespace gts::ui::detail {

void Delivery::deliver() {
  handOver();
  deliver_();
  deleteLater();
}

}  // namespace gts::ui::detail
