; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 08-eq-4.9.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 08-eq-4.9: line 8: min_s ||P_bar_s||_1 >= 1 - eps_T/2 (Eq. 4.9), so ||M^t||_1 min_s ||P_bar_s||_1 >= ||M^t||_1 (1 - eps_T/2)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const e_s Real) ; ||P_s - P_hat_s||_1 for one state s
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(declare-const m Real) ; ||M^t_{s0}||_1, the overlap mass of the t-step distributions
(declare-const o_min Real) ; min_s ||P_bar_s||_1
(assert (let ((a!1 (= (= o_min (- 1.0 (/ eps_T 2.0))) (= e_s eps_T))))
  (and (>= o_min (- 1.0 (/ eps_T 2.0))) a!1))) ; [proof: eq-4.9/01-eq-4.9] Eq. 4.9 at the minimising state
(assert (>= m 0.0)) ; [domain] a mass is non-negative
(define-fun goal () Bool (>= (* m o_min) (* m (- 1.0 (/ eps_T 2.0)))))
(assert (not goal))
(check-sat)
