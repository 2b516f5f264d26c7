; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-absolute-values.smt2
; proof: sec-4.1.5 (claims: sec-4.1.5)
; step 03-absolute-values: line 4: each remaining difference is at most its absolute value
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const Hp Real) ; V_hat^{pi_hat*}_s in M_hat
(declare-const Hs Real) ; V_hat^{pi*}_s in M_hat
(declare-const Vp Real) ; V^{pi_hat*}_s in M
(declare-const Vs Real) ; V^{pi*}_s in M
(define-fun goal () Bool (let ((a!1 (+ (ite (>= (- Vs Hs) 0.0) (- Vs Hs) (- (- Vs Hs)))
              (ite (>= (- Hp Vp) 0.0) (- Hp Vp) (- (- Hp Vp))))))
  (<= (+ (- Vs Hs) 0.0 (- Hp Vp)) a!1)))
(assert (not goal))
(check-sat)
