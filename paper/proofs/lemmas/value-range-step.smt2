; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 value-range-step.smt2
; proof: lemmas
; step value-range-step: value_range, one Bellman step: if every entry of V lies in [0, r/(1-gamma)] and R_s in [0, r], then R_s + gamma <P_s, V> does too (the operator maps the interval into itself; its fixed point is the value)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real)
(declare-const b Real)
(declare-const c Real)
(declare-const m Real)
(assert (and (>= c 0.0) (< c 1.0))) ; [domain] 0 <= gamma < 1
(assert (> m 0.0)) ; [domain] r > 0
(assert (and (>= a 0.0) (<= a m))) ; [premise: reward] R_s in [0, r]
(assert (and (>= b 0.0) (<= b (/ m (- 1.0 c))))) ; [premise: weighted mean of V] <P_s, V> in [0, r/(1-gamma)] (P_s a probability vector)
(define-fun goal () Bool (and (>= (+ a (* c b)) 0.0) (<= (+ a (* c b)) (/ m (- 1.0 c)))))
(assert (not goal))
(check-sat)
