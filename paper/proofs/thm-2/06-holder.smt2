; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-holder.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 06-holder: line 8: Hölder on both inner products
; lemmas: holder
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real) ; ||V - V_hat||_inf
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const gamma Real) ; discount
(declare-const i1 Real) ; <P_{s0} - P_bar_{s0}, V>
(declare-const i3 Real) ; <P_bar_{s0}, V - V_hat>
(declare-const n1 Real) ; ||P_{s0} - P_bar_{s0}||_1
(declare-const o Real) ; ||P_bar_{s0}||_1
(declare-const vinf Real) ; ||V||_inf
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (<= i1 (* n1 vinf)) (<= (- i1) (* n1 vinf)) (>= n1 0.0) (>= vinf 0.0))) ; [lemma: holder]
(assert (and (<= i3 (* o D)) (<= (- i3) (* o D)) (>= o 0.0) (>= D 0.0))) ; [lemma: holder]
(define-fun goal () Bool (let ((a!1 (+ eps_R (* gamma (+ (* n1 vinf) (* o D))))))
  (<= (+ eps_R (* gamma (+ i1 i3))) a!1)))
(assert (not goal))
(check-sat)
