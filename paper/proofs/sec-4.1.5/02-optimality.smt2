; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-optimality.smt2
; proof: sec-4.1.5 (claims: sec-4.1.5)
; step 02-optimality: line 3: V_hat^{pi*}_s - V_hat^{pi_hat*}_s <= 0, since pi_hat* is optimal in M_hat
; lemmas: optimal_policy
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const Hp Real) ; V_hat^{pi_hat*}_s in M_hat
(declare-const Hs Real) ; V_hat^{pi*}_s in M_hat
(declare-const Vp Real) ; V^{pi_hat*}_s in M
(declare-const Vs Real) ; V^{pi*}_s in M
(assert (>= Hp Hs)) ; [lemma: optimal_policy] pi_hat* is optimal in M_hat
(define-fun goal () Bool (<= (+ (- Vs Hs) (- Hs Hp) (- Hp Vp)) (+ (- Vs Hs) 0.0 (- Hp Vp))))
(assert (not goal))
(check-sat)
