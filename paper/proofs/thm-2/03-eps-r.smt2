; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-eps-r.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 03-eps-r: line 3: |R - R_hat| <= eps_R (Eq. 4.3)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real) ; <P_{s0}, V>
(declare-const b Real) ; <P_hat_{s0}, V_hat>
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const gamma Real) ; discount
(declare-const r Real) ; R^pi_{s0}
(declare-const rh Real) ; R_hat^pi_{s0}
(assert (<= (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) eps_R)) ; [premise: Eq. 4.3]
(define-fun goal () Bool (let ((a!1 (+ (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) (* gamma (- a b)))))
  (<= a!1 (+ eps_R (* gamma (- a b))))))
(assert (not goal))
(check-sat)
