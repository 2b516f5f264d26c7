; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-holder.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 03-holder: line 5 (termwise): Hölder on both inner products
; lemmas: holder, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= L2b L2c)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const dinf Real) ; ||R^{pi_t} - R_hat^{pi_t}||_inf
(declare-const i1 Real) ; <P^t - M^t, R>
(declare-const i2 Real) ; <M^t, R - R_hat>
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const nPM Real) ; ||P^t_{s0} - M^t_{s0}||_1
(declare-const rinf Real) ; ||R^{pi_t}||_inf
(assert (and (<= i1 (* nPM rinf)) (<= (- i1) (* nPM rinf)) (>= nPM 0.0) (>= rinf 0.0))) ; [lemma: holder]
(assert (and (<= i2 (* nM dinf)) (<= (- i2) (* nM dinf)) (>= nM 0.0) (>= dinf 0.0))) ; [lemma: holder]
(define-fun goal () Bool (<= (+ i1 i2) (+ (* nPM rinf) (* nM dinf))))
(assert (not goal))
(check-sat)
