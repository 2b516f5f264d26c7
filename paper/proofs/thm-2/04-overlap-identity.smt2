; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-overlap-identity.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 04-overlap-identity: lines 4-6: add and subtract the overlap P_bar in both inner products and regroup
; lemmas: inner_bilinear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real) ; <P_{s0}, V>
(declare-const b Real) ; <P_hat_{s0}, V_hat>
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const gamma Real) ; discount
(declare-const i1 Real) ; <P_{s0} - P_bar_{s0}, V>
(declare-const i2 Real) ; <P_hat_{s0} - P_bar_{s0}, V_hat>
(declare-const i3 Real) ; <P_bar_{s0}, V - V_hat>
(declare-const pv Real) ; <P_bar_{s0}, V>
(declare-const pw Real) ; <P_bar_{s0}, V_hat>
(assert (= i1 (- a pv))) ; [lemma: inner_bilinear] <P - P_bar, V> = <P, V> - <P_bar, V>
(assert (= i2 (- b pw))) ; [lemma: inner_bilinear] <P_hat - P_bar, V_hat> = <P_hat, V_hat> - <P_bar, V_hat>
(assert (= i3 (- pv pw))) ; [lemma: inner_bilinear] <P_bar, V - V_hat>
(define-fun goal () Bool (let ((a!1 (+ eps_R (* gamma (+ (- i1 i2) i3)))))
  (= (+ eps_R (* gamma (- a b))) a!1)))
(assert (not goal))
(check-sat)
