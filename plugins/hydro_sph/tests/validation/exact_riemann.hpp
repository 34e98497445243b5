// Exact solution of the Riemann problem of an ideal gas (Toro 2009, ch. 4): the star-region
// pressure by Newton's method on f_L(p) + f_R(p) + u_R - u_L = 0, then the self-similar solution
// sampled at x/t. For the Sod validation.
#pragma once

#include <cmath>
#include <stdexcept>

namespace validation {

struct GasState {
  double rho, u, P;
};

class ExactRiemann {
 public:
  ExactRiemann(GasState left, GasState right, double gamma) : L_(left), R_(right), g_(gamma) {
    cL_ = std::sqrt(g_ * L_.P / L_.rho);
    cR_ = std::sqrt(g_ * R_.P / R_.rho);
    double p = 0.5 * (L_.P + R_.P);
    for (int it = 0; it < 100; ++it) {
      double fl, dfl, fr, dfr;
      wave(p, L_, cL_, fl, dfl);
      wave(p, R_, cR_, fr, dfr);
      const double dp = (fl + fr + R_.u - L_.u) / (dfl + dfr);
      p = std::max(1e-12, p - dp);
      if (std::abs(dp) < 1e-14 * p) break;
    }
    p_star_ = p;
    double fl, dfl, fr, dfr;
    wave(p, L_, cL_, fl, dfl);
    wave(p, R_, cR_, fr, dfr);
    u_star_ = 0.5 * (L_.u + R_.u) + 0.5 * (fr - fl);
  }
  double p_star() const { return p_star_; }
  double u_star() const { return u_star_; }

  // The state at similarity coordinate s = x / t (interface at x = 0).
  GasState sample(double s) const {
    const double gm = (g_ - 1) / (g_ + 1), gp = 2 / (g_ + 1);
    if (s <= u_star_) {  // left of the contact
      if (p_star_ > L_.P) {  // left shock
        const double sl = L_.u - cL_ * std::sqrt((g_ + 1) / (2 * g_) * p_star_ / L_.P + (g_ - 1) / (2 * g_));
        if (s <= sl) return L_;
        return {L_.rho * (p_star_ / L_.P + gm) / (gm * p_star_ / L_.P + 1), u_star_, p_star_};
      }
      const double c_star = cL_ * std::pow(p_star_ / L_.P, (g_ - 1) / (2 * g_));
      if (s <= L_.u - cL_) return L_;
      if (s >= u_star_ - c_star) return {L_.rho * std::pow(p_star_ / L_.P, 1 / g_), u_star_, p_star_};
      const double base = gp + gm / cL_ * (L_.u - s);  // inside the left fan
      return {L_.rho * std::pow(base, 2 / (g_ - 1)), gp * (cL_ + (g_ - 1) / 2 * L_.u + s),
              L_.P * std::pow(base, 2 * g_ / (g_ - 1))};
    }
    if (p_star_ > R_.P) {  // right shock
      const double sr = R_.u + cR_ * std::sqrt((g_ + 1) / (2 * g_) * p_star_ / R_.P + (g_ - 1) / (2 * g_));
      if (s >= sr) return R_;
      return {R_.rho * (p_star_ / R_.P + gm) / (gm * p_star_ / R_.P + 1), u_star_, p_star_};
    }
    const double c_star = cR_ * std::pow(p_star_ / R_.P, (g_ - 1) / (2 * g_));
    if (s >= R_.u + cR_) return R_;
    if (s <= u_star_ + c_star) return {R_.rho * std::pow(p_star_ / R_.P, 1 / g_), u_star_, p_star_};
    const double base = gp - gm / cR_ * (R_.u - s);
    return {R_.rho * std::pow(base, 2 / (g_ - 1)), gp * (-cR_ + (g_ - 1) / 2 * R_.u + s),
            R_.P * std::pow(base, 2 * g_ / (g_ - 1))};
  }

 private:
  // Toro's f_K(p) and its derivative: shock (p > p_K) or rarefaction.
  void wave(double p, const GasState& K, double c, double& f, double& df) const {
    if (p > K.P) {
      const double A = 2 / ((g_ + 1) * K.rho), B = (g_ - 1) / (g_ + 1) * K.P;
      const double q = std::sqrt(A / (p + B));
      f = (p - K.P) * q;
      df = q * (1 - 0.5 * (p - K.P) / (p + B));
    } else {
      f = 2 * c / (g_ - 1) * (std::pow(p / K.P, (g_ - 1) / (2 * g_)) - 1);
      df = 1 / (K.rho * c) * std::pow(p / K.P, -(g_ + 1) / (2 * g_));
    }
  }
  GasState L_, R_;
  double g_, cL_, cR_, p_star_ = 0, u_star_ = 0;
};

}  // namespace validation
