; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-holder.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 04-holder: second display, line 2 (termwise): Hölder on both inner products
; lemmas: power_range, holder, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= L4 L5)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const dinf Real) ; ||R - R_hat||_inf
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(declare-const i1 Real) ; <P^t_{s0} - M^t_{s0}, R>
(declare-const i2 Real) ; <M^t_{s0}, R - R_hat>
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const nPM Real) ; ||P^t_{s0} - M^t_{s0}||_1
(declare-const rinf Real) ; ||R||_inf
(declare-const w Real) ; gamma^t at the generic step t
(assert (=> (and (>= gamma 0.0) (<= gamma 1.0)) (and (>= w 0.0) (<= w 1.0)))) ; [lemma: power_range] w = gamma^t lies in [0, 1]
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (<= i1 (* nPM rinf)) (<= (- i1) (* nPM rinf)) (>= nPM 0.0) (>= rinf 0.0))) ; [lemma: holder]
(assert (and (<= i2 (* nM dinf)) (<= (- i2) (* nM dinf)) (>= nM 0.0) (>= dinf 0.0))) ; [lemma: holder]
(define-fun goal () Bool (<= (* w (+ i1 i2)) (* w (+ (* nPM rinf) (* nM dinf)))))
(assert (not goal))
(check-sat)
