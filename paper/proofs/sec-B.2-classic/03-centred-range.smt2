; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-centred-range.smt2
; proof: sec-B.2-classic (claims: sec-B.2-classic)
; step 03-centred-range: 0 <= V_{h+1} <= H - h - 1 puts V_{h+1} - k1 in [-k, k]
; lemmas: value_range, sup_norm
; termwise: the goal holds for the generic term; lemma sup_norm gives the sums: (<= cinf k)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const H Real) ; the horizon, an integer >= 1
(declare-const h Real) ; the step, 0 <= h <= H - 1
(declare-const k Real) ; the midpoint (H - h - 1)/2
(declare-const x Real) ; one entry of V_{h+1}
(assert (and (>= H 1.0) (>= h 0.0) (<= h (- H 1.0)))) ; [domain] 0 <= h <= H - 1
(assert (= k (/ (- (- H h) 1.0) 2.0))) ; [definition: the midpoint of [0, H - h - 1]]
(assert (and (>= x 0.0) (<= x (- (- H h) 1.0)))) ; [lemma: value_range] rewards in [0, 1], H - h - 1 steps left
(define-fun goal () Bool (<= (ite (>= (- x k) 0.0) (- x k) (- (- x k))) k))
(assert (not goal))
(check-sat)
