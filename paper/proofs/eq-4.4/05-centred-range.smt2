; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-centred-range.smt2
; proof: eq-4.4 (claims: eq-4.4, eq-4.6, sec-B.1)
; step 05-centred-range: 0 <= V <= 1/(1-gamma) (rewards in [0, 1]) puts every entry of V - k1 in [-k, k]
; lemmas: value_range, sup_norm
; termwise: the goal holds for the generic term; lemma sup_norm gives the sums: (<= cinf k)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const gamma Real) ; discount
(declare-const k Real) ; the midpoint 1/(2(1-gamma))
(declare-const x Real) ; one entry V_{s'} of V
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (= k (/ 1.0 (* 2.0 (- 1.0 gamma))))) ; [definition: the midpoint of [0, 1/(1-gamma)]]
(assert (and (>= x 0.0) (<= x (/ 1.0 (- 1.0 gamma))))) ; [lemma: value_range] rewards of M in [0, 1]
(define-fun goal () Bool (<= (ite (>= (- x k) 0.0) (- x k) (- (- x k))) k))
(assert (not goal))
(check-sat)
