// The registered styles. A style adds two lines here: its factory's declaration (the factory is
// defined in the style's own file) and its entry in the list. An explicit list, not
// self-registering static objects, which a static library drops when nothing refers to their
// file. The order is the order --help and the messages list them in.
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/packings/PackingStyle.hpp"

namespace bdem {

// drivers/loading/
const LoadingTest& ucs_loading_test();
const LoadingTest& punch_loading_test();
const LoadingTest& cutting_loading_test();
const LoadingTest& ucs_failure_loading_test();
const LoadingTest& brazilian_loading_test();

const std::vector<const LoadingTest*>& loading_tests() {
  static const std::vector<const LoadingTest*> all = {
      &ucs_loading_test(),         &punch_loading_test(),     &cutting_loading_test(),
      &ucs_failure_loading_test(), &brazilian_loading_test(),
  };
  return all;
}

// drivers/packings/
const PackingStyle& triangle_packing_style();
const PackingStyle& random_packing_style();
const PackingStyle& file_packing_style();
const PackingStyle& cubic_packing_style();

const std::vector<const PackingStyle*>& packing_styles() {
  static const std::vector<const PackingStyle*> all = {
      &triangle_packing_style(),
      &random_packing_style(),
      &file_packing_style(),
      &cubic_packing_style(),
  };
  return all;
}

} // namespace bdem
