#pragma once
// A continuous second-order transfer function N(s)/D(s), run as a discrete
// biquad obtained with the Tustin (bilinear) map s = (2/dt)(z-1)/(z+1). Tustin
// keeps stable filters stable at any rate and preserves the DC gain exactly,
// which is what the contact loop's steady state (eq. 14) depends on.
namespace bondline::control {

struct SecondOrderPolynomial {
  double s2 = 0.0;
  double s1 = 0.0;
  double s0 = 0.0;
};

class TustinBiquad {
 public:
  // denominator.s2 * (2/dt)^2 + denominator.s1 * (2/dt) + denominator.s0 must be
  // non-zero for every dt used; it is for any D with positive coefficients.
  TustinBiquad(const SecondOrderPolynomial& numerator, const SecondOrderPolynomial& denominator);

  // dt > 0 (the caller validates). A new dt recomputes the coefficients and
  // keeps the past samples, which is exact for the DC part and a small
  // transient otherwise.
  double step(double input, double dt);
  void reset();

 private:
  void discretise(double dt);

  SecondOrderPolynomial numerator_;
  SecondOrderPolynomial denominator_;
  double dt_ = 0.0;
  double b_[3] = {0.0, 0.0, 0.0};
  double a_[2] = {0.0, 0.0};
  double input_1_ = 0.0, input_2_ = 0.0;
  double output_1_ = 0.0, output_2_ = 0.0;
};

}  // namespace bondline::control
