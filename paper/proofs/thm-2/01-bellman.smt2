; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-bellman.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 01-bellman: line 1: V_{s0} - V_hat_{s0} = R - R_hat + gamma (<P, V> - <P_hat, V_hat>) (Eq. 4.5)
; lemmas: bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V0 Real) ; V^pi_{s0}
(declare-const W0 Real) ; V_hat^pi_{s0}
(declare-const a Real) ; <P_{s0}, V>
(declare-const b Real) ; <P_hat_{s0}, V_hat>
(declare-const gamma Real) ; discount
(declare-const r Real) ; R^pi_{s0}
(declare-const rh Real) ; R_hat^pi_{s0}
(assert (= V0 (+ r (* gamma a)))) ; [lemma: bellman]
(assert (= W0 (+ rh (* gamma b)))) ; [lemma: bellman]
(define-fun goal () Bool (= (- V0 W0) (+ (- r rh) (* gamma (- a b)))))
(assert (not goal))
(check-sat)
