; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 12-finite-tight-sum.smt2
; proof: order-bounds (claims: order-bounds)
; step 12-finite-tight-sum: sum_{t<H} (r - (r - eps_R) q^t) = H r - (r - eps_R)(1 - q^H)/(1 - q), the improved finite-horizon bound (eps_T > 0)
; lemmas: geometric_finite, series_linear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const G Real) ; sum_{t<H} q^t
(declare-const H Real) ; horizon
(declare-const S_tight Real) ; sum_{t<H} (r - (r - eps_R) q^t)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_H Real) ; q^H
(declare-const r_max Real) ; rewards lie in [0, r_max]
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q]
(assert (>= H 1.0)) ; [domain] H >= 1
(assert (> eps_T 0.0)) ; [premise: eps_T > 0]
(assert (let ((a!1 (=> (distinct q 1.0) (= (* G (- 1.0 q)) (- 1.0 q_H)))))
  (and a!1 (=> (= q 1.0) (= G H))))) ; [lemma: geometric_finite]
(assert (= S_tight (- (* H r_max) (* (- r_max eps_R) G)))) ; [lemma: series_linear] linearity
(define-fun goal () Bool (= S_tight (- (* H r_max) (* (- r_max eps_R) (/ 2.0 eps_T) (- 1.0 q_H)))))
(assert (not goal))
(check-sat)
