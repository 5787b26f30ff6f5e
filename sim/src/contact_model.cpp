#include "bondline/sim/contact_model.hpp"

namespace bondline::sim {

ErpCfm contactErpCfm(double stiffness, double damping, double step_s) {
  const double denominator = step_s * stiffness + damping;
  return ErpCfm{step_s * stiffness / denominator, 1.0 / denominator};
}

}  // namespace bondline::sim
