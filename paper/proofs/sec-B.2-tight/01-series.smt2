; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-series.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 01-series: lines 1-3 (termwise): V_{0,s0} - V_hat_{0,s0} = sum_{t<H} <P^t, R^{pi_t}> - <P_hat^t, R_hat^{pi_t}>, split by adding and subtracting the overlap
; lemmas: inner_bilinear, bellman, series_linear
; termwise: the goal holds for the generic term; lemma series_linear gives the sums: (= L1 L2)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const L1 Real) ; sum on line 2
(declare-const d Real) ; V_{0,s0} - V_hat_{0,s0}
(declare-const i1 Real) ; <P^t - M^t, R>
(declare-const i2 Real) ; <M^t, R - R_hat>
(declare-const i3 Real) ; <M^t - P_hat^t, R_hat>
(declare-const x1 Real) ; <P^t_{s0}, R^{pi_t}>
(declare-const x2 Real) ; <M^t_{s0}, R^{pi_t}>
(declare-const x3 Real) ; <M^t_{s0}, R_hat^{pi_t}>
(declare-const x4 Real) ; <P_hat^t_{s0}, R_hat^{pi_t}>
(assert (= i1 (- x1 x2))) ; [lemma: inner_bilinear]
(assert (= i2 (- x2 x3))) ; [lemma: inner_bilinear]
(assert (= i3 (- x3 x4))) ; [lemma: inner_bilinear]
(assert (= d L1)) ; [lemma: bellman] the value over H steps is the finite sum with P^t = prod_{i<t} P^{pi_i} (App. B.2)
(define-fun goal () Bool (= (- x1 x4) (+ i1 i2 i3)))
(assert (not goal))
(check-sat)
