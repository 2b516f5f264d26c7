; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-add-zero.smt2
; proof: sec-4.1.5 (claims: sec-4.1.5)
; step 01-add-zero: lines 1-2: add and subtract V_hat^{pi*}_s and V_hat^{pi_hat*}_s, then regroup
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const Hp Real) ; V_hat^{pi_hat*}_s in M_hat
(declare-const Hs Real) ; V_hat^{pi*}_s in M_hat
(declare-const Vp Real) ; V^{pi_hat*}_s in M
(declare-const Vs Real) ; V^{pi*}_s in M
(define-fun goal () Bool (= (- Vs Vp) (+ (- Vs Hs) (- Hs Hp) (- Hp Vp))))
(assert (not goal))
(check-sat)
