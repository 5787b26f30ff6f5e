#pragma once
// Surfaces are specified physically, as a spring of stiffness k (N/m) and a
// damper c (N s/m) in parallel. ODE's contact constraint with error reduction
// ERP and constraint force mixing CFM behaves, for step h, exactly like that
// spring-damper when
//     ERP = h k / (h k + c),   CFM = 1 / (h k + c)
// (ODE manual, "How to use ERP and CFM"). When a pair of geoms touches at n
// points, each point gets k/n and c/n so that the patch as a whole has the
// declared stiffness however ODE samples it.
namespace bondline::sim {

struct ErpCfm {
  double erp = 0.2;
  double cfm = 1e-5;
};

ErpCfm contactErpCfm(double stiffness, double damping, double step_s);

}  // namespace bondline::sim
