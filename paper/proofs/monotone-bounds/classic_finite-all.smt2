; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 classic_finite-all.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step classic_finite-all: classic_finite = eps_R H + eps_T r H(H-1)/4 is non-decreasing in each of H >= 1, eps_T, eps_R, r_max
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const H Real) ; horizon
(declare-const eps_R Real) ; reward error
(declare-const eps_R_2 Real) ; a second eps_R
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const eps_T_2 Real)
(declare-const r_max Real) ; rewards lie in [0, r_max]
(declare-const r_max_2 Real) ; a second r_max
(assert (and (>= H 1.0) (>= eps_T 0.0) (>= eps_R 0.0) (> r_max 0.0))) ; [domain] domain
(assert (and (>= eps_T_2 eps_T) (>= eps_R_2 eps_R) (>= r_max_2 r_max))) ; [domain] second points
(define-fun goal () Bool (let ((a!1 (+ (* eps_R H) (/ (* (* eps_T r_max) H (- H 1.0)) 4.0)))
      (a!2 (+ (* eps_R (+ H 1.0)) (/ (* (* eps_T r_max) (+ H 1.0) H) 4.0)))
      (a!3 (+ (* eps_R_2 H) (/ (* eps_T_2 r_max_2 H (- H 1.0)) 4.0))))
  (and (<= a!1 a!2) (<= a!1 a!3))))
(assert (not goal))
(check-sat)
