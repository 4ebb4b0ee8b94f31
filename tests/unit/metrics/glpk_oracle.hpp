#pragma once
// Independent oracle for the min-weight LP: GLPK's primal simplex (tolerances tightened to 1e-10,
// no presolve) on the ORIGINAL formulation (variables w and l, no substitution).

#include <glpk.h>

#include <Eigen/Core>
#include <vector>

namespace frogger::testing {

struct GlpkSolution {
  bool feasible = false;
  bool optimal = false;
  double l = 0.0;
  double sum_dual = 0.0;  ///< GLPK's dual value (multiplier) of the row 1^T w = 1
};

inline GlpkSolution glpk_min_weight(const Eigen::Matrix<double, 6, Eigen::Dynamic>& W) {
  const int m = static_cast<int>(W.cols());
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  // Columns 1..m: w_j (free); column m+1: l (free), objective max l.
  glp_add_cols(lp, m + 1);
  for (int j = 1; j <= m + 1; ++j) glp_set_col_bnds(lp, j, GLP_FR, 0.0, 0.0);
  glp_set_obj_coef(lp, m + 1, 1.0);
  // Rows 1..6: W w = 0; row 7: 1^T w = 1; rows 8..7+m: w_j - l >= 0.
  glp_add_rows(lp, 7 + m);
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  const auto add = [&](int row, int col, double value) {
    ia.push_back(row);
    ja.push_back(col);
    ar.push_back(value);
  };
  for (int r = 0; r < 6; ++r) {
    glp_set_row_bnds(lp, r + 1, GLP_FX, 0.0, 0.0);
    for (int j = 0; j < m; ++j) {
      if (W(r, j) != 0.0) add(r + 1, j + 1, W(r, j));
    }
  }
  glp_set_row_bnds(lp, 7, GLP_FX, 1.0, 1.0);
  for (int j = 0; j < m; ++j) add(7, j + 1, 1.0);
  for (int j = 0; j < m; ++j) {
    glp_set_row_bnds(lp, 8 + j, GLP_LO, 0.0, 0.0);
    add(8 + j, j + 1, 1.0);
    add(8 + j, m + 1, -1.0);
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  parm.tol_bnd = 1e-10;
  parm.tol_dj = 1e-10;
  glp_simplex(lp, &parm);
  GlpkSolution solution;
  const int status = glp_get_status(lp);
  solution.l = glp_get_obj_val(lp);
  solution.sum_dual = glp_get_row_dual(lp, 7);
  solution.optimal = status == GLP_OPT;
  solution.feasible = status != GLP_NOFEAS;
  glp_delete_prob(lp);
  return solution;
}

}  // namespace frogger::testing
