; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-series.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 01-series: first display, line 2: V_{s0} - V_hat_{s0} = sum_t gamma^t <P^t_{s0}, R> - gamma^t <P_hat^t_{s0}, R_hat> (the value as a series, Sec. 4.1)
; lemmas: bellman, series_linear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const L2 Real) ; the series on line 2 of the proof
(declare-const S1 Real) ; sum_t gamma^t <P^t_{s0}, R>
(declare-const S4 Real) ; sum_t gamma^t <P_hat^t_{s0}, R_hat>
(declare-const V Real) ; V^pi_{s0}
(declare-const Vh Real) ; V_hat^pi_{s0}
(declare-const d Real) ; V^pi_{s0} - V_hat^pi_{s0}
(assert (and (= V S1) (= Vh S4))) ; [lemma: bellman] V = sum_t gamma^t (P^t R)
(assert (= L2 (- S1 S4))) ; [lemma: series_linear] difference of two convergent series
(assert (= d (- V Vh))) ; [definition: the gap]
(define-fun goal () Bool (= d L2))
(assert (not goal))
(check-sat)
