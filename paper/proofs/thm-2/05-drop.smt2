; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-drop.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 05-drop: line 7: <P_hat - P_bar, V_hat> >= 0 (P_hat - P_bar >= 0 entrywise; V_hat >= 0 since rewards are >= 0), so it is dropped
; lemmas: value_range, inner_sign
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const gamma Real) ; discount
(declare-const i1 Real) ; <P_{s0} - P_bar_{s0}, V>
(declare-const i2 Real) ; <P_hat_{s0} - P_bar_{s0}, V_hat>
(declare-const i3 Real) ; <P_bar_{s0}, V - V_hat>
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (>= i2 0.0)) ; [lemma: inner_sign] P_hat - P_bar >= 0 and V_hat >= 0
(define-fun goal () Bool (let ((a!1 (+ eps_R (* gamma (+ (- i1 i2) i3)))))
  (<= a!1 (+ eps_R (* gamma (+ i1 i3))))))
(assert (not goal))
(check-sat)
