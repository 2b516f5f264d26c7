; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-eq-4.9.smt2
; proof: eq-4.9 (claims: eq-4.9)
; step 01-eq-4.9: Eq. 4.2 with Eq. 4.8: ||P_bar_s||_1 = 1 - ||P_s - P_hat_s||_1/2 >= 1 - eps_T/2 (equality exactly when the row's L1 distance is eps_T)
; lemmas: stochastic_mass, overlap_identity
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const e_s Real) ; ||P_s - P_hat_s||_1 for one state s
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(declare-const o_s Real) ; ||P_bar_s||_1, the mass of the row overlap min(P_s, P_hat_s)
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (= (* 2.0 o_s) (- 2.0 e_s)) (>= o_s 0.0) (>= e_s 0.0))) ; [lemma: overlap_identity] rows are probability vectors (mass 1)
(assert (and (>= e_s 0.0) (<= e_s eps_T))) ; [premise: Eq. 4.2] ||P_s - P_hat_s||_1 <= eps_T
(define-fun goal () Bool (let ((a!1 (= (= o_s (- 1.0 (/ eps_T 2.0))) (= e_s eps_T))))
  (and (>= o_s (- 1.0 (/ eps_T 2.0))) a!1)))
(assert (not goal))
(check-sat)
