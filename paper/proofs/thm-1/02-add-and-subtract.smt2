; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-add-and-subtract.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 02-add-and-subtract: first display, lines 3-5 (termwise): <P^t, R> - <P_hat^t, R_hat> = <P^t - M^t, R> + <M^t, R - R_hat> + <M^t - P_hat^t, R_hat>
; lemmas: inner_bilinear, series_linear
; termwise: the goal holds for the generic term; lemma series_linear gives the sums: (= L2 L3)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const i1 Real) ; <P^t_{s0} - M^t_{s0}, R>
(declare-const i2 Real) ; <M^t_{s0}, R - R_hat>
(declare-const i3 Real) ; <M^t_{s0} - P_hat^t_{s0}, R_hat>
(declare-const w Real) ; gamma^t at the generic step t
(declare-const x1 Real) ; <P^t_{s0}, R>
(declare-const x2 Real) ; <M^t_{s0}, R>
(declare-const x3 Real) ; <M^t_{s0}, R_hat>
(declare-const x4 Real) ; <P_hat^t_{s0}, R_hat>
(assert (= i1 (- x1 x2))) ; [lemma: inner_bilinear]
(assert (= i2 (- x2 x3))) ; [lemma: inner_bilinear]
(assert (= i3 (- x3 x4))) ; [lemma: inner_bilinear]
(define-fun goal () Bool (= (* w (- x1 x4)) (* w (+ i1 i2 i3))))
(assert (not goal))
(check-sat)
