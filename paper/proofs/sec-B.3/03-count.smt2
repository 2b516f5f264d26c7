; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-count.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 03-count: first display: the sum has |S| - 1 terms, each at most eps_T (Eq. B.1), so |P_{s,s_x} - P_hat_{s,s_x}| <= (|S| - 1) eps_T
; lemmas: sum_of_bounded
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const n Int) ; |S|, the number of abstract states
(declare-const off Real) ; sum_{s' in S} |P^o_{s,s'} - P^o_hat_{s,s'}| (the diagonal term is 0)
(declare-const x Real) ; P^o_{s,s_x}
(declare-const xh Real) ; P^o_hat_{s,s_x}
(assert (<= off (* (to_real (- n 1)) eps_T))) ; [lemma: sum_of_bounded] |S| - 1 entries off the diagonal, each within eps_T
(assert (<= (ite (>= (- x xh) 0.0) (- x xh) (- xh x)) off)) ; [step: 02-s-x-entry]
(define-fun goal () Bool (let ((a!1 (<= (ite (>= (- x xh) 0.0) (- x xh) (- xh x))
               (* (to_real (- n 1)) eps_T)))
      (a!2 (<= off (* (to_real (- n 1)) eps_T))))
  (and a!1 a!2)))
(assert (not goal))
(check-sat)
