; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-centring.smt2
; proof: sec-B.2-classic (claims: sec-B.2-classic)
; step 02-centring: line 3: centring V_{h+1} at (H-h-1)/2 leaves <P - P_hat, V_{h+1}> unchanged (rows have mass 1)
; lemmas: stochastic_mass, inner_bilinear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real) ; <P^{pi_h}_s, V_{h+1}>
(declare-const ac Real) ; <P_s, V_{h+1} - k 1>
(declare-const b Real) ; <P_hat^{pi_h}_s, V_{h+1}>
(declare-const bc Real) ; <P_hat_s, V_{h+1} - k 1>
(declare-const k Real) ; the midpoint (H - h - 1)/2
(assert (= ac (- a k))) ; [lemma: inner_bilinear] <P_s, V - k 1> = <P_s, V> - k
(assert (= bc (- b k))) ; [lemma: inner_bilinear] <P_hat_s, V - k 1> = <P_hat_s, V> - k
(define-fun goal () Bool (= (ite (>= (- a b) 0.0) (- a b) (- (- a b)))
   (ite (>= (- ac bc) 0.0) (- ac bc) (- (- ac bc)))))
(assert (not goal))
(check-sat)
