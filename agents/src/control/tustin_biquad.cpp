#include "bondline/agents/control/tustin_biquad.hpp"

namespace bondline::control {

TustinBiquad::TustinBiquad(const SecondOrderPolynomial& numerator, const SecondOrderPolynomial& denominator)
    : numerator_(numerator), denominator_(denominator) {}

void TustinBiquad::discretise(double dt) {
  // Substituting s = c (1 - z^-1) / (1 + z^-1) and multiplying through by (1 + z^-1)^2.
  const double c = 2.0 / dt;
  const double c2 = c * c;
  const auto coefficients = [c, c2](const SecondOrderPolynomial& p, double out[3]) {
    out[0] = p.s2 * c2 + p.s1 * c + p.s0;
    out[1] = 2.0 * (p.s0 - p.s2 * c2);
    out[2] = p.s2 * c2 - p.s1 * c + p.s0;
  };
  double denominator[3];
  coefficients(numerator_, b_);
  coefficients(denominator_, denominator);
  for (double& b : b_) b /= denominator[0];
  a_[0] = denominator[1] / denominator[0];
  a_[1] = denominator[2] / denominator[0];
  dt_ = dt;
}

double TustinBiquad::step(double input, double dt) {
  if (dt != dt_) discretise(dt);
  const double output =
      b_[0] * input + b_[1] * input_1_ + b_[2] * input_2_ - a_[0] * output_1_ - a_[1] * output_2_;
  input_2_ = input_1_;
  input_1_ = input;
  output_2_ = output_1_;
  output_1_ = output;
  return output;
}

void TustinBiquad::reset() { input_1_ = input_2_ = output_1_ = output_2_ = 0.0; }

}  // namespace bondline::control
