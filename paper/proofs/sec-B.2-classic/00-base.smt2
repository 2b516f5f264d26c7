; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 00-base.smt2
; proof: sec-B.2-classic (claims: sec-B.2-classic)
; step 00-base: base of the induction: at h = H both values are 0 (V_{H,s} = 0) and the sum is empty
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D0 Real) ; ||V_h - V_hat_h||_inf
(declare-const S0 Real) ; sum_{i=h}^{H-1} (eps_R + eps_T (H-i-1)/2)
(assert (and (= D0 0.0) (= S0 0.0))) ; [definition: h = H]
(define-fun goal () Bool (<= D0 S0))
(assert (not goal))
(check-sat)
